# The pushing controller: MPPI over unicycle robot kinematics and the learned box dynamics ensemble.
add_library(pushflow_mppi_push STATIC push_rollout.cpp)
target_include_directories(pushflow_mppi_push PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_mppi_push PUBLIC pushflow_pnn pushflow_mppi_core PRIVATE pushflow_warnings)

# The default model file lives beside the plugin; relative `model` paths are resolved from the working directory.
set(PUSHFLOW_MPPI_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

pushflow_add_plugin(NAME mppi SOURCES mppi_node.cpp LIBS pushflow_mppi_push)
target_compile_definitions(pushflow_mppi PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")

# The node source is compiled into the test as well, which reaches it through its plugin entry point.
pushflow_add_test(NAME mppi_test SOURCES mppi_test.cpp mppi_node.cpp
  LIBS pushflow_mppi_push pushflow::sdk)
if(TARGET mppi_test)
  target_compile_definitions(mppi_test PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")
endif()

# Benchmark of one controller iteration (not a test): prints timings and GFLOP/s, see README.md.
add_executable(mppi_bench mppi_bench.cpp)
target_link_libraries(mppi_bench PRIVATE pushflow_mppi_push pushflow_warnings)
target_compile_definitions(mppi_bench PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")

# The shipped model against held-out simulated pushes.
pushflow_add_test(NAME pnn_box_model_test SOURCES pnn_box_model_test.cpp LIBS pushflow_pnn)
if(TARGET pnn_box_model_test)
  target_compile_definitions(pnn_box_model_test PRIVATE PUSHFLOW_MPPI_ASSETS="${PUSHFLOW_MPPI_ASSETS_DIR}")
endif()
