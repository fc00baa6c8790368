pushflow_add_plugin(NAME state_estimator
  NODE_SOURCES state_estimator_node.cpp pose_tracker.cpp robot_state_at.cpp robot_lag_watch.cpp
  LIBS pushflow_filters
  TEST state_estimator_test.cpp)

# Time per measurement of each filter and the effect of the warm-up gate on start-up velocities; prints its
# figures. Not a test.
add_executable(state_estimator_benchmark state_estimator_benchmark.cpp)
target_link_libraries(state_estimator_benchmark PRIVATE pushflow_state_estimator_core pushflow_warnings)
