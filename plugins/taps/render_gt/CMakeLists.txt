# The ground truth a recorded frame lacks (depth, the box's visible mask), rendered by the simulated world's renderer.
pushflow_add_plugin(NAME render_gt
  NODE_SOURCES render_gt_node.cpp
  LIBS pushflow_sim opencv_imgcodecs
  TEST render_gt_test.cpp)
