# Generated message code lives in one shared library so the host and every plugin share one descriptor pool.
set(PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/pushflow/graph.proto ${CMAKE_CURRENT_SOURCE_DIR}/pushflow/messages.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/pushflow/model_card.proto)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN_DIR}/pushflow)
set(GEN_SRCS)
foreach(p ${PROTO_FILES})
  get_filename_component(stem ${p} NAME_WE)
  list(APPEND GEN_SRCS ${GEN_DIR}/pushflow/${stem}.pb.cc)
  add_custom_command(
    OUTPUT ${GEN_DIR}/pushflow/${stem}.pb.cc ${GEN_DIR}/pushflow/${stem}.pb.h
    COMMAND protobuf::protoc --cpp_out=${GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR} ${p}
    DEPENDS ${p} protobuf::protoc
    COMMENT "protoc ${stem}.proto")
endforeach()
add_library(pushflow_proto SHARED ${GEN_SRCS})
target_include_directories(pushflow_proto PUBLIC $<BUILD_INTERFACE:${GEN_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pushflow_proto PUBLIC protobuf::libprotobuf)
add_library(pushflow::proto ALIAS pushflow_proto)
set_target_properties(pushflow_proto PROPERTIES EXPORT_NAME proto)
