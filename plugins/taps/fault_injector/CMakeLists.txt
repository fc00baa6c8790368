pushflow_add_plugin(NAME fault_injector NODE_SOURCES fault_injector_node.cpp fault_plan.cpp content_faults.cpp
                    TEST fault_injector_test.cpp)
