pushflow_add_plugin(NAME trajectory_plot
  NODE_SOURCES trajectory_plot_node.cpp
  LIBS pushflow::object_model opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen
  TEST trajectory_plot_test.cpp)
