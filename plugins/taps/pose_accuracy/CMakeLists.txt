pushflow_add_plugin(NAME pose_accuracy NODE_SOURCES pose_accuracy_node.cpp LIBS pushflow::pose_metrics pushflow::camera
  TEST pose_accuracy_test.cpp)
