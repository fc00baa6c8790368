# The node's logic is a static library so the unit test and the benchmark can drive it without loading the plugin.
add_library(pushflow_pose_to_bbox_core STATIC
  roi_projection.cpp
  roi_crop.cpp
  roi_output.cpp
  pose_to_bbox_node.cpp)
target_include_directories(pushflow_pose_to_bbox_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_pose_to_bbox_core
  PUBLIC pushflow::sdk pushflow_surface_codes opencv_imgproc
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME pose_to_bbox SOURCES plugin.cpp LIBS pushflow_pose_to_bbox_core)

pushflow_add_test(NAME pose_to_bbox_test SOURCES pose_to_bbox_test.cpp LIBS pushflow_pose_to_bbox_core opencv_calib3d)

# Time per call (projection, crop and resize); prints its figures. Not a test.
add_executable(pose_to_bbox_benchmark pose_to_bbox_benchmark.cpp)
target_link_libraries(pose_to_bbox_benchmark PRIVATE pushflow_pose_to_bbox_core pushflow_warnings)
