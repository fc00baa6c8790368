# Helpers shared by every folder.

# pushflow_add_plugin(NAME name SOURCES ... [LIBS ...])
# Builds plugins/<name>/ into build/plugins/libpushflow_<name>.so, the file the loader looks for (the CMake target is
# pushflow_plugin_<name>)
# (OUTPUT_DIR puts it elsewhere: test plugins go to build/tests/plugins).
function(pushflow_add_plugin)
  cmake_parse_arguments(P "" "NAME;OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  if(NOT P_OUTPUT_DIR)
    set(P_OUTPUT_DIR ${PUSHFLOW_PLUGIN_OUTPUT_DIR})
  endif()
  add_library(pushflow_plugin_${P_NAME} MODULE ${P_SOURCES})
  target_link_libraries(pushflow_plugin_${P_NAME} PRIVATE pushflow::sdk pushflow_warnings ${P_LIBS})
  set_target_properties(pushflow_plugin_${P_NAME} PROPERTIES
    PREFIX "lib" OUTPUT_NAME pushflow_${P_NAME} LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR})
  add_dependencies(pushflow_plugins pushflow_plugin_${P_NAME})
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
