# Regions of Interest: where a RoI lies in its frame (the pixel convention), the thesis' projection of a 3D box to a
# square, padded 2D box, the bilinear crop, the one RoI message (pushflow::RoiFrame) that RoI makers emit, and a box
# prediction carried to a frame's time on the robot's motion.
add_library(pushflow_roi STATIC roi_geometry.cpp roi_projection.cpp roi_crop.cpp roi_frame.cpp robot_motion.cpp)
add_library(pushflow::roi ALIAS pushflow_roi)
target_include_directories(pushflow_roi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_roi PUBLIC pushflow::sdk pushflow::camera Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc pushflow_warnings)

pushflow_add_test(NAME roi_test SOURCES test/roi_geometry_test.cpp test/roi_projection_test.cpp
  test/robot_motion_test.cpp LIBS pushflow_roi)

# Time per RoI of the projection, square, pad, crop and resize, three ways; prints its figures. Not a test.
add_executable(roi_crop_benchmark roi_crop_benchmark.cpp)
target_link_libraries(roi_crop_benchmark PRIVATE pushflow_roi opencv_imgproc pushflow_warnings)
