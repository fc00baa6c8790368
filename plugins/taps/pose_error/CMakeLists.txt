pushflow_add_plugin(NAME pose_error NODE_SOURCES pose_error_node.cpp LIBS Eigen3::Eigen TEST pose_error_test.cpp)
