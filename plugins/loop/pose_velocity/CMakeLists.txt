pushflow_add_plugin(NAME pose_velocity NODE_SOURCES pose_velocity_node.cpp LIBS pushflow::filters
  TEST pose_velocity_test.cpp)
