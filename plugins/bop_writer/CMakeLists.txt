# bop_writer: BOP dataset writing (JSON, PNG, models, GT info) as a library, and the sink node around it.
add_library(pushflow_bop_format STATIC
  json_writer.cpp
  model_info.cpp
  gt_annotation.cpp
  bop_dataset_writer.cpp
  frame_selector.cpp)
target_include_directories(pushflow_bop_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_bop_format
  PUBLIC pushflow_surface_codes Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME bop_writer SOURCES bop_writer_node.cpp LIBS pushflow_bop_format)
# The project's box model is the default object model.
target_compile_definitions(pushflow_bop_writer PRIVATE
  PUSHFLOW_BOP_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/plugins/sim_world/assets/obj_000001.ply")

pushflow_add_test(NAME bop_writer_test SOURCES bop_writer_test.cpp LIBS pushflow_bop_format)
