# The pushing controller: MPPI over unicycle robot kinematics and the learned box dynamics ensemble (the pushing
# problem itself is in plugins/lib/mppi).

pushflow_add_plugin(NAME mppi NODE_SOURCES mppi_node.cpp LIBS pushflow::mppi TEST mppi_test.cpp)

# Benchmark of one controller iteration (not a test): prints timings and GFLOP/s, see README.md.
add_executable(mppi_benchmark mppi_benchmark.cpp)
target_link_libraries(mppi_benchmark PRIVATE pushflow::mppi pushflow_warnings)

# The shipped model against held-out simulated pushes.
pushflow_add_test(NAME pnn_box_model_test SOURCES pnn_box_model_test.cpp LIBS pushflow::pnn)
