# Test-only plugins (test doubles, named test_*). They go to build/tests/plugins, which only the tests search.
set(TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugins)
foreach(name test_recorder test_stamp_shift test_busy_relay test_sampler test_figures)
  pushflow_add_plugin(NAME ${name} SOURCES ${name}.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
endforeach()
# A plugin built against another ABI version, and a library that is no plugin at all.
pushflow_add_plugin(NAME test_wrong_abi SOURCES test_wrong_abi.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
add_library(pushflow_test_not_a_plugin MODULE test_not_a_plugin.cpp)
set_target_properties(pushflow_test_not_a_plugin PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR})
add_dependencies(pushflow_plugins pushflow_test_not_a_plugin)
