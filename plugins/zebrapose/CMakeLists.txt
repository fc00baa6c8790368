# The dense-correspondence CNN (ZebraPose-style, ONNX) on OpenCV DNN. The wiring test drives the executor's input
# aligner, hence pushflow::runtime.
pushflow_add_plugin(NAME zebrapose
  NODE_SOURCES zebrapose_node.cpp code_net.cpp
  LIBS pushflow_model_card pushflow_surface_codes opencv_dnn
  TEST zebrapose_test.cpp TEST_LIBS pushflow::runtime)

# Every perception stage's time per call in one run, on one thread, on one simulated frame: pose_to_bbox, zebrapose,
# pnp (150 and 25 hypotheses), cnn_detector, and the detector's cost over the projection's. Prints a table. Not a test.
add_executable(perception_benchmark perception_benchmark.cpp)
target_link_libraries(perception_benchmark PRIVATE
  pushflow_zebrapose_core pushflow_cnn_detector_core pushflow_pose_to_bbox_core pushflow::pnp_solver pushflow_sim
  opencv_imgcodecs pushflow_warnings)
