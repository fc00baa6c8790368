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

# Time per RoI of rendering and decoding; prints its figures. Not a test.
add_executable(render_codes_benchmark render_codes_benchmark.cpp)
target_link_libraries(render_codes_benchmark PRIVATE pushflow_render_codes_core pushflow_warnings)
target_compile_definitions(render_codes_benchmark PRIVATE PUSHFLOW_RENDER_CODES_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
