# The one-step box pose predictor (thesis eq. 1-2); shares its model file with the mppi plugin.
get_filename_component(PUSHFLOW_MPPI_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../mppi/assets ABSOLUTE)

pushflow_add_plugin(NAME predictor
  NODE_SOURCES predictor_node.cpp object_pose_prediction.cpp
  LIBS pushflow_pnn
  TEST predictor_test.cpp)
# The default model path (PredictorOptions::model), for the node and its test.
target_compile_definitions(pushflow_predictor_core PUBLIC PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")
