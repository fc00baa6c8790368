# A live view of a run in Foxglove: a Foxglove WebSocket server (websocketpp on standalone asio) in a tap node.
find_package(websocketpp QUIET)
find_package(nlohmann_json QUIET)
find_path(PUSHFLOW_ASIO_INCLUDE_DIR asio.hpp)
if(NOT websocketpp_FOUND OR NOT nlohmann_json_FOUND OR NOT PUSHFLOW_ASIO_INCLUDE_DIR)
  message(WARNING "foxglove_bridge not built: it needs websocketpp, standalone asio and nlohmann_json "
                  "(libwebsocketpp-dev libasio-dev nlohmann-json3-dev)")
  return()
endif()

# Foxglove's message schemas (schemas/foxglove/*.proto), compiled into a static library that only this plugin links:
# their descriptors join the process's generated pool under the package `foxglove`, beside pushflow's own.
file(GLOB FOXGLOVE_PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/foxglove/*.proto)
set(FOXGLOVE_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${FOXGLOVE_GEN_DIR}/foxglove)
set(FOXGLOVE_GEN_SRCS)
foreach(p ${FOXGLOVE_PROTOS})
  get_filename_component(stem ${p} NAME_WE)
  list(APPEND FOXGLOVE_GEN_SRCS ${FOXGLOVE_GEN_DIR}/foxglove/${stem}.pb.cc)
  add_custom_command(
    OUTPUT ${FOXGLOVE_GEN_DIR}/foxglove/${stem}.pb.cc ${FOXGLOVE_GEN_DIR}/foxglove/${stem}.pb.h
    COMMAND protobuf::protoc --cpp_out=${FOXGLOVE_GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}/schemas ${p}
    DEPENDS ${FOXGLOVE_PROTOS} protobuf::protoc
    COMMENT "protoc foxglove/${stem}.proto")
endforeach()
add_library(pushflow_foxglove_schemas STATIC ${FOXGLOVE_GEN_SRCS})
set_target_properties(pushflow_foxglove_schemas PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pushflow_foxglove_schemas PUBLIC ${FOXGLOVE_GEN_DIR})
target_link_libraries(pushflow_foxglove_schemas PUBLIC protobuf::libprotobuf)

pushflow_add_plugin(NAME foxglove_bridge
  NODE_SOURCES foxglove_bridge_node.cpp foxglove_messages.cpp protocol.cpp ws_server.cpp
  LIBS pushflow_foxglove_schemas pushflow::message_schema pushflow::camera pushflow::object_model websocketpp::websocketpp
       nlohmann_json::nlohmann_json Threads::Threads opencv_imgcodecs
  TEST foxglove_bridge_test.cpp)
target_include_directories(pushflow_foxglove_bridge_core SYSTEM PRIVATE ${PUSHFLOW_ASIO_INCLUDE_DIR})
target_compile_definitions(pushflow_foxglove_bridge_core PUBLIC ASIO_STANDALONE)
