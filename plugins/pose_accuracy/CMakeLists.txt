pushflow_add_plugin(NAME pose_accuracy NODE_SOURCES pose_accuracy_node.cpp LIBS pose_metrics pushflow_surface_codes
  TEST pose_accuracy_test.cpp)
# The project's box model is the default object model.
target_compile_definitions(pushflow_pose_accuracy_core PUBLIC
  PUSHFLOW_DEFAULT_OBJECT_MODEL="${PROJECT_SOURCE_DIR}/plugins/sim_world/assets/obj_000001.ply")
