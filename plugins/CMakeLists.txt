# The plugins, one folder each (one .so), grouped by the part they play:
#   loop/      the stages of the pushing loop: RoI, correspondences, PnP, the camera pose, the running start, the
#              state estimator, the predictor and the controller
#   robot_io/  what a graph's robot is: the simulated world, a BOP dataset, a bag, ROS topics in and out
#   taps/      what watches a run without steering it: accuracy and error metrics, overlays, plots, recordings,
#              datasets, faults
#   basics/    the smallest plugins (a counter and a relay) for examples, tests and the executor benchmark
# lib/ holds the libraries that several plugins and tools share; assets/ the shared assets.
add_custom_target(pushflow_plugins)
add_subdirectory(lib)
foreach(group basics loop robot_io taps)
  add_subdirectory(${group})
endforeach()
