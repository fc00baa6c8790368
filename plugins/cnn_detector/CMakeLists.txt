# The full-frame detector baseline (CenterNet-style, ONNX) on OpenCV DNN. The node and its helpers are a static library
# so the unit test and perception_benchmark can drive them without loading the plugin. The RoI is made by pose_to_bbox's
# own code (pushflow_pose_to_bbox_core: square, pad, crop, and the roi_image-then-roi emission).
pushflow_add_plugin(NAME cnn_detector
  NODE_SOURCES cnn_detector_node.cpp letterbox.cpp detection_decoder.cpp detector_net.cpp
  LIBS pushflow_model_card pushflow_pose_to_bbox_core pushflow_surface_codes opencv_dnn opencv_imgproc
  TEST cnn_detector_test.cpp)

# Its time per frame against pose_to_bbox's is measured by perception_benchmark (plugins/zebrapose/).
