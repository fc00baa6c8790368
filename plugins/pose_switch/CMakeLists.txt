pushflow_add_plugin(NAME pose_switch SOURCES pose_switch.cpp)
