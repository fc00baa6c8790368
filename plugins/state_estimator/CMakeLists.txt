# The node's logic is a static library so the unit test can drive it without loading the plugin.
add_library(pushflow_state_estimator_core STATIC
  pose_tracker.cpp
  robot_state_at.cpp
  state_estimator_node.cpp)
target_include_directories(pushflow_state_estimator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_state_estimator_core PUBLIC pushflow::sdk pushflow_filters PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME state_estimator SOURCES plugin.cpp LIBS pushflow_state_estimator_core)

pushflow_add_test(NAME state_estimator_test SOURCES state_estimator_test.cpp LIBS pushflow_state_estimator_core)

# Time per measurement of each filter and the effect of the warm-up gate on start-up velocities; prints its
# figures. Not a test.
add_executable(state_estimator_benchmark state_estimator_benchmark.cpp)
target_link_libraries(state_estimator_benchmark PRIVATE pushflow_state_estimator_core pushflow_warnings)
