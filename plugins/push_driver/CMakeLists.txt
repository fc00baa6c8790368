# push_driver: randomized in-contact pushes for data collection, and the step log they produce. The policy and the
# node are a static library so the unit test can drive the node without loading the plugin.
add_library(pushflow_push_driver_core STATIC push_policy.cpp push_driver_node.cpp)
target_include_directories(pushflow_push_driver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_push_driver_core PUBLIC pushflow::sdk pushflow_pnn PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME push_driver SOURCES plugin.cpp LIBS pushflow_push_driver_core)

pushflow_add_test(NAME push_driver_test SOURCES push_driver_test.cpp LIBS pushflow_push_driver_core)
