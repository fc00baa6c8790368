pushflow_add_plugin(NAME pose_to_bbox
  NODE_SOURCES pose_to_bbox_node.cpp
  LIBS pushflow_roi pushflow_object_model
  TEST pose_to_bbox_test.cpp TEST_LIBS opencv_calib3d)

