pushflow_add_plugin(NAME pose_overlay
  NODE_SOURCES pose_overlay_node.cpp overlay_drawing.cpp
  LIBS pushflow_roi pushflow_object_model opencv_imgproc opencv_imgcodecs
  TEST pose_overlay_test.cpp)
