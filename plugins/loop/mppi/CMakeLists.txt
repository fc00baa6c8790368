# The pushing controller: MPPI over unicycle robot kinematics and the learned box dynamics ensemble (the pushing
# problem itself is in plugins/lib/mppi).

pushflow_add_plugin(NAME mppi NODE_SOURCES mppi_node.cpp LIBS pushflow::mppi pushflow::object_model TEST mppi_test.cpp)

# Benchmark of one controller iteration (not a test): prints timings and GFLOP/s, see README.md.
add_executable(mppi_benchmark mppi_benchmark.cpp)
target_link_libraries(mppi_benchmark PRIVATE pushflow::mppi pushflow_warnings)

# The shipped model against held-out simulated pushes.
pushflow_add_test(NAME pnn_box_model_test SOURCES pnn_box_model_test.cpp LIBS pushflow::pnn)

# Closed loop through the CLI: a MoCap push that used to lose the box 0.85 m from the goal (seed 10006, goal (4, 2):
# the robot stalled there and backed off the box) now ends as a success. One trial, about 1 s.
if(PUSHFLOW_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tools/pushflow/CMakeLists.txt)
  add_test(NAME mppi_mocap_push_seed_10006
    COMMAND $<TARGET_FILE:pushflow> run ${PROJECT_SOURCE_DIR}/graphs/push_mocap.pbtxt --set executor.seed=10006
            --set world.goal=4,2 --set mppi.goal=4,2 --quiet)
  set_tests_properties(mppi_mocap_push_seed_10006 PROPERTIES
    PASS_REGULAR_EXPRESSION "trial 0 success" FAIL_REGULAR_EXPRESSION "contact lost|timeout" TIMEOUT 60)
endif()
