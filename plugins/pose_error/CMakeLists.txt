pushflow_add_plugin(NAME pose_error SOURCES pose_error.cpp LIBS Eigen3::Eigen)
