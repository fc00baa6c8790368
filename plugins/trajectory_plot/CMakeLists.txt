pushflow_add_plugin(NAME trajectory_plot SOURCES trajectory_plot.cpp LIBS opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen)
