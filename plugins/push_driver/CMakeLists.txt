# push_driver: randomized in-contact pushes for data collection, and the step log they produce.
add_library(pushflow_push_policy STATIC push_policy.cpp)
target_include_directories(pushflow_push_policy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_push_policy PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME push_driver SOURCES push_driver_node.cpp LIBS pushflow_push_policy pushflow_pnn)

pushflow_add_test(NAME push_driver_test SOURCES push_driver_test.cpp LIBS pushflow_push_policy)
