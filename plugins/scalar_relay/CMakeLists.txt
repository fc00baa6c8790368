pushflow_add_plugin(NAME scalar_relay SOURCES scalar_relay.cpp)
