# pushflow_add_plugin: the one definition, used by the plugins in this tree (through cmake/pushflow.cmake) and by
# plugins built outside it (installed beside pushflowConfig.cmake, which includes it after find_package(pushflow)).
#
# pushflow_add_plugin(NAME name [NODE_SOURCES ...] [SOURCES ...] [LIBS ...] [TEST test.cpp ...] [TEST_LIBS ...]
#                     [OUTPUT_DIR dir])
# The one layout of a plugin folder plugins/<group>/<name>/: the node's code (NODE_SOURCES: <name>_node.cpp and helpers)
# becomes the static library pushflow_<name>_core; plugin.cpp (SOURCES, by default plugin.cpp when NODE_SOURCES is
# given), which holds only the PUSHFLOW_PLUGIN entry, links it into <build>/plugins/libpushflow_<name>.so, the file
# the loader looks for (target pushflow_plugin_<name>); TEST sources make the unit test <name>_test, which links the
# core and so never goes through the extern "C" entry point. LIBS are what the node's code needs. Test doubles in
# tests/plugins give only SOURCES and OUTPUT_DIR (build/tests/plugins).
# A plugin built into the default folder is installed into PUSHFLOW_INSTALL_PLUGINDIR (lib/pushflow/plugins), where
# an installed `pushflow` looks for plugins by default.
include(GNUInstallDirs)
if(NOT DEFINED PUSHFLOW_INSTALL_PLUGINDIR)
  set(PUSHFLOW_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/pushflow/plugins)
endif()

function(pushflow_add_plugin)
  cmake_parse_arguments(P "" "NAME;OUTPUT_DIR" "NODE_SOURCES;SOURCES;LIBS;TEST;TEST_LIBS" ${ARGN})
  if(NOT P_NAME OR NOT (P_SOURCES OR P_NODE_SOURCES))
    message(FATAL_ERROR "pushflow_add_plugin needs NAME and SOURCES or NODE_SOURCES")
  endif()
  set(install_plugin OFF)
  if(NOT P_OUTPUT_DIR)
    set(install_plugin ON)
    if(PUSHFLOW_PLUGIN_OUTPUT_DIR)
      set(P_OUTPUT_DIR ${PUSHFLOW_PLUGIN_OUTPUT_DIR})
    else()
      set(P_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
    endif()
  endif()
  # In this tree plugins compile with the project's warnings and are built by the pushflow_plugins target.
  set(warnings)
  if(TARGET pushflow_warnings)
    set(warnings pushflow_warnings)
  endif()
  set(module_libs ${P_LIBS})
  if(P_NODE_SOURCES)
    if(NOT P_SOURCES)
      set(P_SOURCES plugin.cpp)
    endif()
    add_library(pushflow_${P_NAME}_core STATIC ${P_NODE_SOURCES})
    set_target_properties(pushflow_${P_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
    # The folder's headers are the plugin's own: PRIVATE, so that no other plugin can include them (shared stage code
    # goes in a library of plugins/lib). The plugin's own files and its test find them beside themselves.
    target_include_directories(pushflow_${P_NAME}_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(pushflow_${P_NAME}_core PUBLIC pushflow::sdk ${P_LIBS} PRIVATE ${warnings})
    set(module_libs pushflow_${P_NAME}_core)
  endif()
  # Targets are pushflow_plugin_<name> (libraries are pushflow_<lib>); the file is libpushflow_<name>.so.
  add_library(pushflow_plugin_${P_NAME} MODULE ${P_SOURCES})
  target_link_libraries(pushflow_plugin_${P_NAME} PRIVATE pushflow::sdk ${warnings} ${module_libs})
  file(RELATIVE_PATH plugin_to_libdir /${PUSHFLOW_INSTALL_PLUGINDIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(pushflow_plugin_${P_NAME} PROPERTIES
    PREFIX "lib" OUTPUT_NAME pushflow_${P_NAME} LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR}
    INSTALL_RPATH "$ORIGIN/${plugin_to_libdir}")
  if(TARGET pushflow_plugins)
    add_dependencies(pushflow_plugins pushflow_plugin_${P_NAME})
  endif()
  if(install_plugin)
    install(TARGETS pushflow_plugin_${P_NAME} LIBRARY DESTINATION ${PUSHFLOW_INSTALL_PLUGINDIR})
  endif()
  if(P_TEST)
    if(COMMAND pushflow_add_test)
      pushflow_add_test(NAME ${P_NAME}_test SOURCES ${P_TEST} LIBS pushflow_${P_NAME}_core ${P_TEST_LIBS})
    else()
      # Outside the tree: a plain executable registered with ctest; TEST_LIBS bring the test framework.
      add_executable(${P_NAME}_test ${P_TEST})
      target_link_libraries(${P_NAME}_test PRIVATE pushflow_${P_NAME}_core ${P_TEST_LIBS})
      add_test(NAME ${P_NAME}_test COMMAND ${P_NAME}_test)
    endif()
  endif()
endfunction()
