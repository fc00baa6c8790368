# The one-step box pose predictor (thesis eq. 1-2); shares its model file (plugins/assets/pnn_box.pnn) with mppi.

pushflow_add_plugin(NAME predictor
  NODE_SOURCES predictor_node.cpp object_pose_prediction.cpp
  LIBS pushflow_pnn
  TEST predictor_test.cpp)
