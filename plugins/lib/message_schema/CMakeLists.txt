# The protobuf schema (name + FileDescriptorSet) of a port's messages, for the MCAP files and the live view.
add_library(pushflow_message_schema STATIC message_schema.cpp)
add_library(pushflow::message_schema ALIAS pushflow_message_schema)
target_include_directories(pushflow_message_schema PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_message_schema PUBLIC pushflow::sdk PRIVATE pushflow_warnings)

pushflow_add_test(NAME message_schema_test SOURCES message_schema_test.cpp LIBS pushflow_message_schema)
