# Ablation / upper bound: correspondences from ground-truth code maps.
pushflow_add_plugin(NAME render_codes
  NODE_SOURCES render_codes_node.cpp code_noise.cpp
  LIBS pushflow_surface_codes opencv_imgproc
  TEST render_codes_test.cpp)

# Time per RoI of rendering and decoding; prints its figures. Not a test.
add_executable(render_codes_benchmark render_codes_benchmark.cpp)
target_link_libraries(render_codes_benchmark PRIVATE pushflow_render_codes_core pushflow_warnings)
