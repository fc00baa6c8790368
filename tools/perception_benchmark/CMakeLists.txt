# Every perception stage's time per call in one run, on one thread, on one simulated frame: the plugins pose_to_bbox,
# zebrapose, pnp (150 and 25 hypotheses), region_tracker and cnn_detector, loaded as a graph loads them and driven through the SDK's
# test double of the context. Prints a table. Not a test.
add_executable(perception_benchmark perception_benchmark.cpp)
target_link_libraries(perception_benchmark PRIVATE pushflow::runtime pushflow_sim opencv_imgcodecs opencv_imgproc
  pushflow_warnings)
add_dependencies(perception_benchmark pushflow_plugins)
