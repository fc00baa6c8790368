# The pushing controller: MPPI over unicycle robot kinematics and the learned box dynamics ensemble (the pushing
# problem itself is in plugins/lib/mppi).

# The default model file lives beside the plugin; relative `model` paths are resolved from the working directory.
set(PUSHFLOW_MPPI_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

pushflow_add_plugin(NAME mppi NODE_SOURCES mppi_node.cpp LIBS pushflow::mppi TEST mppi_test.cpp)
target_compile_definitions(pushflow_mppi_core PUBLIC PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")

# Benchmark of one controller iteration (not a test): prints timings and GFLOP/s, see README.md.
add_executable(mppi_bench mppi_bench.cpp)
target_link_libraries(mppi_bench PRIVATE pushflow::mppi pushflow_warnings)
target_compile_definitions(mppi_bench PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")

# The shipped model against held-out simulated pushes.
pushflow_add_test(NAME pnn_box_model_test SOURCES pnn_box_model_test.cpp LIBS pushflow::pnn)
if(TARGET pnn_box_model_test)
  target_compile_definitions(pnn_box_model_test PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")
endif()
