pushflow_add_plugin(NAME mcap_player NODE_SOURCES mcap_player_node.cpp
  LIBS pushflow::mcap pushflow::message_schema TEST mcap_player_test.cpp)
