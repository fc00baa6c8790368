# `cmake --install <build> [--prefix <dir>]`: what a plugin built outside this tree needs, and the CLI to run it.
#   bin/pushflow                                   the CLI (finds lib/pushflow/plugins by itself)
#   lib/libpushflow_{sdk,proto,runtime}.so         the SDK plugins link, its messages, the runtime the CLI links
#   lib/pushflow/plugins/libpushflow_<name>.so     the shipped plugins
#   include/pushflow/                              SDK headers (node.h, pushflow.h, ..., testing/), *.pb.h, *.proto;
#                                                  not runtime/: the loader, executor and graph files are the host's
#   lib/cmake/pushflow/                            pushflowConfig.cmake: pushflow::sdk, ::cli, pushflow_add_plugin
#   lib/pkgconfig/pushflow.pc                      the same SDK for pkg-config
#   share/pushflow/assets, plugins/<group>/<name>/assets,  shared assets, plugin-private models, graph files
#     graphs/
include(CMakePackageConfigHelpers)
set(PUSHFLOW_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pushflow)

# Installed binaries find the libraries relative to themselves, so the prefix can be moved.
file(RELATIVE_PATH bin_to_libdir /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(pushflow_sdk pushflow_proto pushflow_runtime PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS pushflow_sdk pushflow_proto EXPORT pushflowTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET pushflow)  # PUSHFLOW_ONLY may leave the CLI out
  set_target_properties(pushflow PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_libdir}" EXPORT_NAME cli)
  install(TARGETS pushflow EXPORT pushflowTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS pushflow_runtime LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/framework/include/pushflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN runtime EXCLUDE)
install(DIRECTORY ${PROJECT_BINARY_DIR}/proto/gen/pushflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.pb.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/proto/pushflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.proto")

install(EXPORT pushflowTargets NAMESPACE pushflow:: DESTINATION ${PUSHFLOW_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/pushflowConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pushflowConfig.cmake INSTALL_DESTINATION ${PUSHFLOW_INSTALL_CMAKEDIR}
  PATH_VARS PUSHFLOW_INSTALL_PLUGINDIR)
# 0.x: a minor release may change the plugin ABI, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pushflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pushflowConfig.cmake ${PROJECT_BINARY_DIR}/pushflowConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/pushflow_plugin.cmake DESTINATION ${PUSHFLOW_INSTALL_CMAKEDIR})

# pkg-config: the .pc file finds its prefix from its own folder.
file(RELATIVE_PATH pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" pc_to_prefix "${pc_to_prefix}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/pushflow.pc.in ${PROJECT_BINARY_DIR}/pushflow.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pushflow.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The shared assets (plugins/assets/) are installed by framework/CMakeLists.txt (pushflow/assets.h finds them).
# Plugin-private assets keep their source-tree layout under share/pushflow, so relative defaults such as
# plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt resolve when pushflow runs from there.
file(GLOB asset_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugins/*/*/assets)
foreach(dir ${asset_dirs})
  if(IS_DIRECTORY ${dir})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${dir})
    get_filename_component(parent ${rel} DIRECTORY)
    install(DIRECTORY ${dir} DESTINATION ${CMAKE_INSTALL_DATADIR}/pushflow/${parent} OPTIONAL)
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/graphs DESTINATION ${CMAKE_INSTALL_DATADIR}/pushflow)

# The Python tools (tools/pushflow_tools): the package and the entry scripts beside it in <libdir>/pushflow/python,
# where each script finds the package as it does in the source tree, and links to them in <bindir>:
# pushflow-experiment, pushflow-soak, pushflow-summarize-trials.
# Run from there, they read graphs and assets from share/pushflow and run <bindir>/pushflow.
set(PUSHFLOW_INSTALL_PYTHONDIR ${CMAKE_INSTALL_LIBDIR}/pushflow/python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/pushflow_tools DESTINATION ${PUSHFLOW_INSTALL_PYTHONDIR}
        PATTERN tests EXCLUDE PATTERN __pycache__ EXCLUDE PATTERN CMakeLists.txt EXCLUDE)
foreach(script experiments/experiment.py soak/soak.py eval/summarize_trials.py)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/${script} DESTINATION ${PUSHFLOW_INSTALL_PYTHONDIR})
  get_filename_component(name ${script} NAME_WE)
  file(RELATIVE_PATH link_target /${CMAKE_INSTALL_BINDIR} /${PUSHFLOW_INSTALL_PYTHONDIR}/${name}.py)
  string(REPLACE "_" "-" link ${name})
  install(CODE "file(MAKE_DIRECTORY \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    file(CREATE_LINK ${link_target} \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/pushflow-${link}\"
         SYMBOLIC)")
endforeach()
