pushflow_add_plugin(NAME mcap_recorder NODE_SOURCES mcap_recorder_node.cpp
  LIBS pushflow::mcap pushflow::message_schema pushflow::output_files TEST mcap_recorder_test.cpp)
