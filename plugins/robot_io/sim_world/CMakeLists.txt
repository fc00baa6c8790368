# The simulated world as a source node; the simulation itself lives in plugins/lib/sim.
pushflow_add_plugin(NAME sim_world
  NODE_SOURCES sim_world_node.cpp sim_world_messages.cpp
  LIBS pushflow_sim
  TEST sim_world_test.cpp)

# Rendering and physics speed (prints figures; not a test).
add_executable(sim_world_benchmark sim_world_benchmark.cpp)
target_link_libraries(sim_world_benchmark PRIVATE pushflow_sim opencv_imgcodecs pushflow_warnings)

# The plugin through the CLI: the world alone times out after 2 s of simulated time and stops the graph.
if(PUSHFLOW_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tools/pushflow/CMakeLists.txt)
  add_test(NAME sim_world_cli_run
    COMMAND $<TARGET_FILE:pushflow> run ${CMAKE_CURRENT_SOURCE_DIR}/examples/sim_world_alone.pbtxt --quiet)
  set_tests_properties(sim_world_cli_run PROPERTIES PASS_REGULAR_EXPRESSION "timeout at t = 2\\.0" TIMEOUT 120)
endif()
