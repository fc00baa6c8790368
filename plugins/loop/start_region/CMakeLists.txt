pushflow_add_plugin(NAME start_region NODE_SOURCES start_region_node.cpp LIBS Eigen3::Eigen TEST start_region_test.cpp)
