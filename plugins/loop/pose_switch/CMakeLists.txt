pushflow_add_plugin(NAME pose_switch NODE_SOURCES pose_switch_node.cpp TEST pose_switch_test.cpp)
