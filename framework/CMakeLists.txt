# pushflow::sdk — what plugins link: contracts, port types, interpolation, the image codec (libpushflow_sdk.so).
add_library(pushflow_sdk SHARED
  src/sdk/node.cpp
  src/sdk/interpolate.cpp
  src/sdk/image_codec.cpp
  src/sdk/assets.cpp)
target_include_directories(pushflow_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pushflow_sdk PUBLIC pushflow::proto spdlog::spdlog opencv_core Eigen3::Eigen PRIVATE pushflow_warnings)
add_library(pushflow::sdk ALIAS pushflow_sdk)
set_target_properties(pushflow_sdk PROPERTIES EXPORT_NAME sdk)

# pushflow::runtime — what hosts link: plugin loader, graph files and validator, executor, profiler.
add_library(pushflow_runtime SHARED
  src/runtime/plugin_loader.cpp
  src/runtime/graph_file.cpp
  src/runtime/param_parse.cpp
  src/runtime/validator.cpp
  src/runtime/input_aligner.cpp
  src/runtime/executor.cpp
  src/runtime/executor_contexts.cpp
  src/runtime/executor_delivery.cpp
  src/runtime/executor_invocation.cpp
  src/runtime/executor_lifecycle.cpp
  src/runtime/executor_report.cpp
  src/runtime/executor_scheduling.cpp
  src/runtime/executor_sim_loop.cpp
  src/runtime/executor_tbb.cpp
  src/runtime/executor_ticks.cpp
  src/runtime/executor_wall_loop.cpp
  src/runtime/executor_wiring.cpp
  src/runtime/profiler.cpp
  src/runtime/graph_report.cpp)
target_link_libraries(pushflow_runtime PUBLIC pushflow::sdk TBB::tbb ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE pushflow_warnings)
# Plugins are looked for in the build tree; an installed runtime looks beside itself, in <libdir>/pushflow/plugins.
file(RELATIVE_PATH plugin_dir_from_libdir /${CMAKE_INSTALL_LIBDIR} /${PUSHFLOW_INSTALL_PLUGINDIR})
target_compile_definitions(pushflow_runtime PRIVATE PUSHFLOW_DEFAULT_PLUGIN_DIR="${PUSHFLOW_PLUGIN_OUTPUT_DIR}"
  PUSHFLOW_INSTALLED_PLUGIN_DIR_FROM_LIBDIR="${plugin_dir_from_libdir}")
add_library(pushflow::runtime ALIAS pushflow_runtime)

# The shared assets (plugins/assets/) are installed into <datadir>/pushflow/assets; pushflow::find_asset
# (pushflow/assets.h) looks in $PUSHFLOW_ASSETS_DIR, then there (found from libpushflow_sdk.so's folder, so an
# installed tree can move), then in this source tree.
include(GNUInstallDirs)
set(PUSHFLOW_INSTALL_ASSETSDIR ${CMAKE_INSTALL_DATADIR}/pushflow/assets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plugins/assets/ DESTINATION ${PUSHFLOW_INSTALL_ASSETSDIR})
file(RELATIVE_PATH assets_dir_from_libdir /${CMAKE_INSTALL_LIBDIR} /${PUSHFLOW_INSTALL_ASSETSDIR})
target_compile_definitions(pushflow_sdk PRIVATE
  PUSHFLOW_SDK_INSTALLED_ASSETS_DIR_FROM_LIBDIR="${assets_dir_from_libdir}"
  PUSHFLOW_SDK_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
target_link_libraries(pushflow_sdk PRIVATE ${CMAKE_DL_LIBS})
