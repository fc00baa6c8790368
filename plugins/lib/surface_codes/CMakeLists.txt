# Surface codes (ZebraPose): object meshes, balanced 2-means code building, the class -> point dictionary, RoI
# geometry, code map decoding and ground-truth code map rendering.
add_library(pushflow_surface_codes STATIC
  src/ply_reader.cpp
  src/object_model.cpp
  src/triangle_mesh.cpp
  src/surface_sampling.cpp
  src/code_builder.cpp
  src/code_book.cpp
  src/roi_geometry.cpp
  src/message_geometry.cpp
  src/code_map.cpp
  src/code_map_decoder.cpp
  src/nearest_point_index.cpp
  src/code_map_renderer.cpp)
add_library(pushflow::surface_codes ALIAS pushflow_surface_codes)
target_include_directories(pushflow_surface_codes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_surface_codes
  PUBLIC pushflow::sdk Eigen3::Eigen opencv_core
  PRIVATE pushflow_warnings)

pushflow_add_test(NAME surface_codes_test
  SOURCES
    test/ply_reader_test.cpp
    test/code_builder_test.cpp
    test/code_book_test.cpp
    test/roi_geometry_test.cpp
    test/code_map_decoder_test.cpp
    test/nearest_point_index_test.cpp
    test/code_map_renderer_test.cpp
  LIBS pushflow_surface_codes)
