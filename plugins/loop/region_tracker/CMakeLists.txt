# The region tracker (plugins/lib/region_tracking) as a loop stage: seeded by the prediction, in place of codes + pnp.
pushflow_add_plugin(NAME region_tracker
  NODE_SOURCES region_tracker_node.cpp
  LIBS pushflow_region_tracking pushflow_model_card
  TEST region_tracker_test.cpp
  TEST_LIBS pushflow_sim)
