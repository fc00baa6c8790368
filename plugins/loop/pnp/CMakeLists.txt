pushflow_add_plugin(NAME pnp NODE_SOURCES pnp_node.cpp pose_conversion.cpp LIBS pushflow::pnp_solver pushflow::camera TEST pnp_test.cpp)
