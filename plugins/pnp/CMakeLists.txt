# The node's logic is a static library so the unit test can drive it without loading the plugin.
add_library(pushflow_pnp_core STATIC
  pose_conversion.cpp
  pnp_node.cpp)
target_include_directories(pushflow_pnp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_pnp_core PUBLIC pushflow::sdk pnp_solver PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME pnp SOURCES plugin.cpp LIBS pushflow_pnp_core)

pushflow_add_test(NAME pnp_test SOURCES pnp_test.cpp LIBS pushflow_pnp_core)
