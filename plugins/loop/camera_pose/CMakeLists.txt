pushflow_add_plugin(NAME camera_pose NODE_SOURCES camera_pose_node.cpp TEST camera_pose_test.cpp)
