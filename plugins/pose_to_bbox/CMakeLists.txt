pushflow_add_plugin(NAME pose_to_bbox
  NODE_SOURCES pose_to_bbox_node.cpp roi_projection.cpp roi_crop.cpp roi_output.cpp
  LIBS pushflow_surface_codes opencv_imgproc
  TEST pose_to_bbox_test.cpp TEST_LIBS opencv_calib3d)

# Time per call (projection, crop and resize); prints its figures. Not a test.
add_executable(pose_to_bbox_benchmark pose_to_bbox_benchmark.cpp)
target_link_libraries(pose_to_bbox_benchmark PRIVATE pushflow_pose_to_bbox_core pushflow_warnings)
