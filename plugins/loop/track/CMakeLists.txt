pushflow_add_plugin(NAME track
  NODE_SOURCES track_node.cpp track_state_machine.cpp
  LIBS pushflow_object_model pushflow_camera pushflow_roi opencv_imgproc
  TEST track_test.cpp)
