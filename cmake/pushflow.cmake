# Helpers shared by every folder.

# pushflow_add_plugin(NAME name [NODE_SOURCES ...] [SOURCES ...] [LIBS ...] [TEST test.cpp ...] [TEST_LIBS ...]
#                     [OUTPUT_DIR dir])
# The one layout of a plugin folder plugins/<name>/: the node's code (NODE_SOURCES: <name>_node.cpp and helpers)
# becomes the static library pushflow_<name>_core; plugin.cpp (SOURCES, by default plugin.cpp when NODE_SOURCES is
# given), which holds only the PUSHFLOW_PLUGIN entry, links it into build/plugins/libpushflow_<name>.so, the file
# the loader looks for (target pushflow_plugin_<name>); TEST sources make the unit test <name>_test, which links the
# core and so never goes through the extern "C" entry point. LIBS are what the node's code needs. Test doubles in tests/plugins give only SOURCES
# and OUTPUT_DIR (build/tests/plugins).
function(pushflow_add_plugin)
  cmake_parse_arguments(P "" "NAME;OUTPUT_DIR" "NODE_SOURCES;SOURCES;LIBS;TEST;TEST_LIBS" ${ARGN})
  if(NOT P_OUTPUT_DIR)
    set(P_OUTPUT_DIR ${PUSHFLOW_PLUGIN_OUTPUT_DIR})
  endif()
  set(module_libs ${P_LIBS})
  if(P_NODE_SOURCES)
    if(NOT P_SOURCES)
      set(P_SOURCES plugin.cpp)
    endif()
    add_library(pushflow_${P_NAME}_core STATIC ${P_NODE_SOURCES})
    target_include_directories(pushflow_${P_NAME}_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(pushflow_${P_NAME}_core PUBLIC pushflow::sdk ${P_LIBS} PRIVATE pushflow_warnings)
    set(module_libs pushflow_${P_NAME}_core)
  endif()
  # Targets are pushflow_plugin_<name> (libraries are pushflow_<lib>); the file is libpushflow_<name>.so.
  add_library(pushflow_plugin_${P_NAME} MODULE ${P_SOURCES})
  target_link_libraries(pushflow_plugin_${P_NAME} PRIVATE pushflow::sdk pushflow_warnings ${module_libs})
  set_target_properties(pushflow_plugin_${P_NAME} PROPERTIES
    PREFIX "lib" OUTPUT_NAME pushflow_${P_NAME} LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR})
  add_dependencies(pushflow_plugins pushflow_plugin_${P_NAME})
  if(P_TEST)
    pushflow_add_test(NAME ${P_NAME}_test SOURCES ${P_TEST} LIBS pushflow_${P_NAME}_core ${P_TEST_LIBS})
  endif()
endfunction()

# pushflow_add_test(NAME name SOURCES ... [LIBS ...] [LABELS ...])
# One GoogleTest binary, registered with ctest. Tests run from the build tree and find plugins there.
function(pushflow_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT PUSHFLOW_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE GTest::gtest GTest::gtest_main pushflow_warnings ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE
    PUSHFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PUSHFLOW_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins")
  add_dependencies(${T_NAME} pushflow_plugins)
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PUSHFLOW_PLUGIN_PATH=${CMAKE_BINARY_DIR}/tests/plugins" LABELS "${T_LABELS}")
endfunction()

# pushflow_add_subfolders([SKIP name...]): add_subdirectory for every subfolder with a CMakeLists.txt, in sorted
# order, honouring PUSHFLOW_ONLY (plugins/, plugins/lib/ and tools/ use it).
function(pushflow_add_subfolders)
  cmake_parse_arguments(S "" "" "SKIP" ${ARGN})
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(child IN_LIST S_SKIP OR (PUSHFLOW_ONLY AND NOT child IN_LIST PUSHFLOW_ONLY))
      continue()
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
