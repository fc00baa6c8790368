# The simulated world as a source node; the simulation itself lives in plugins/lib/sim.
add_executable(sim_world_bench sim_world_bench.cpp)
target_link_libraries(sim_world_bench PRIVATE pushflow_sim opencv_imgcodecs pushflow_warnings)
