# Surface codes (ZebraPose): balanced 2-means code building over the object model's surface (plugins/lib/object_model),
# the class -> point dictionary, code map decoding over a RoI (plugins/lib/roi) and ground-truth code map rendering
# through the camera model (plugins/lib/camera).
add_library(pushflow_surface_codes STATIC
  src/surface_sampling.cpp
  src/code_builder.cpp
  src/code_book.cpp
  src/code_map.cpp
  src/code_map_decoder.cpp
  src/nearest_point_index.cpp
  src/code_map_renderer.cpp)
add_library(pushflow::surface_codes ALIAS pushflow_surface_codes)
target_include_directories(pushflow_surface_codes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_surface_codes
  PUBLIC pushflow::sdk pushflow::object_model pushflow::camera pushflow::roi Eigen3::Eigen opencv_core
  PRIVATE pushflow_warnings)

pushflow_add_test(NAME surface_codes_test
  SOURCES
    test/code_builder_test.cpp
    test/code_book_test.cpp
    test/code_map_decoder_test.cpp
    test/nearest_point_index_test.cpp
    test/code_map_renderer_test.cpp
  LIBS pushflow_surface_codes)
