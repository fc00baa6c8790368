# The full-frame detector baseline (CenterNet-style, ONNX) on OpenCV DNN. The node and its helpers are a static library
# so the unit test and perception_benchmark can drive them without loading the plugin. The RoI is made by pose_to_bbox's
# own code (pushflow_pose_to_bbox_core: square, pad, crop, and the roi_image-then-roi emission).
add_library(pushflow_cnn_detector_core STATIC
  letterbox.cpp
  detection_decoder.cpp
  detector_net.cpp
  cnn_detector_node.cpp)
target_include_directories(pushflow_cnn_detector_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_cnn_detector_core
  PUBLIC pushflow::sdk pushflow_model_card pushflow_pose_to_bbox_core pushflow_surface_codes opencv_dnn opencv_imgproc
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME cnn_detector SOURCES plugin.cpp LIBS pushflow_cnn_detector_core)

pushflow_add_test(NAME cnn_detector_test SOURCES cnn_detector_test.cpp LIBS pushflow_cnn_detector_core)

# Its time per frame against pose_to_bbox's is measured by perception_benchmark (plugins/zebrapose/).
