# Helpers shared by every folder.

# pushflow_add_plugin(NAME name [NODE_SOURCES ...] [SOURCES ...] [LIBS ...] [TEST ...] [TEST_LIBS ...] [OUTPUT_DIR dir])
# lives in pushflow_plugin.cmake, which is installed too: plugins outside the tree use the same definition.
include(${CMAKE_CURRENT_LIST_DIR}/pushflow_plugin.cmake)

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
