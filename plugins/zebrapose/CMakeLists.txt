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
