pushflow_add_plugin(NAME pnp NODE_SOURCES pnp_node.cpp pose_conversion.cpp LIBS pushflow::pnp_solver TEST pnp_test.cpp)
