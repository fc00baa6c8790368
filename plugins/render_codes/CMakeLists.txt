# Ablation / upper bound: correspondences from ground-truth code maps. The node is a static library so the unit test
# can drive it without loading the plugin.
add_library(pushflow_render_codes_core STATIC
  code_noise.cpp
  render_codes_node.cpp)
target_include_directories(pushflow_render_codes_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_render_codes_core
  PUBLIC pushflow::sdk pushflow_surface_codes opencv_imgproc
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME render_codes SOURCES plugin.cpp LIBS pushflow_render_codes_core)

pushflow_add_test(NAME render_codes_test SOURCES render_codes_test.cpp LIBS pushflow_render_codes_core)
