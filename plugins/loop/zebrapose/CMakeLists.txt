# The dense-correspondence CNN (ZebraPose-style, ONNX) on OpenCV DNN.
pushflow_add_plugin(NAME zebrapose
  NODE_SOURCES zebrapose_node.cpp code_net.cpp
  LIBS pushflow_model_card pushflow_surface_codes opencv_dnn
  TEST zebrapose_test.cpp)

