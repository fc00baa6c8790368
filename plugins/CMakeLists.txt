# Every folder here with a CMakeLists.txt is one plugin (one .so), except lib/, which holds the libraries that
# several plugins and tools share (simulation, PNN, MPPI core, filters, geometry, metrics).
add_custom_target(pushflow_plugins)
add_subdirectory(lib)
pushflow_add_subfolders(SKIP lib)
