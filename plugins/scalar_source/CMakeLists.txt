pushflow_add_plugin(NAME scalar_source SOURCES scalar_source.cpp)
