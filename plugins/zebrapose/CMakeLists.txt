# The dense-correspondence CNN (ZebraPose-style, ONNX) on OpenCV DNN. The node and its helpers are a static library
# so the unit test can drive them without loading the plugin.
add_library(pushflow_zebrapose_core STATIC
  code_net.cpp
  zebrapose_node.cpp)
target_include_directories(pushflow_zebrapose_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_zebrapose_core
  PUBLIC pushflow::sdk pushflow_model_card pushflow_surface_codes opencv_dnn
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME zebrapose SOURCES plugin.cpp LIBS pushflow_zebrapose_core)

# The wiring test drives the executor's input aligner, hence pushflow::runtime.
pushflow_add_test(NAME zebrapose_test SOURCES zebrapose_test.cpp LIBS pushflow_zebrapose_core pushflow::runtime)

# Every perception stage's time per call in one run, on one thread, on one simulated frame: pose_to_bbox, zebrapose,
# pnp (150 and 25 hypotheses), cnn_detector, and the detector's cost over the projection's. Prints a table. Not a test.
add_executable(perception_benchmark perception_benchmark.cpp)
target_link_libraries(perception_benchmark PRIVATE
  pushflow_zebrapose_core pushflow_cnn_detector_core pushflow_pose_to_bbox_core pnp_solver pushflow_sim
  opencv_imgcodecs pushflow_warnings)
target_compile_definitions(perception_benchmark PRIVATE PUSHFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
