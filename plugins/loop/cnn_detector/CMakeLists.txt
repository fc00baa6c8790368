# The full-frame detector baseline (CenterNet-style, ONNX) on OpenCV DNN. The node and its helpers are a static library
# so the unit test can drive them without loading the plugin. The RoI is made as pose_to_bbox makes it (plugins/lib/roi:
# square, pad, crop, the one RoI message).
pushflow_add_plugin(NAME cnn_detector
  NODE_SOURCES cnn_detector_node.cpp letterbox.cpp detection_decoder.cpp detector_net.cpp
  LIBS pushflow_model_card pushflow_roi opencv_dnn opencv_imgproc
  TEST cnn_detector_test.cpp)

# Its time per frame against pose_to_bbox's is measured by perception_benchmark (tools/perception_benchmark/).
