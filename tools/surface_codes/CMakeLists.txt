# pushflow-surface-codes: builds the ZebraPose surface codes (class -> 3D point dictionary) of an object mesh.
add_executable(pushflow-surface-codes surface_codes_main.cpp)
target_link_libraries(pushflow-surface-codes PRIVATE pushflow_surface_codes pushflow_tool_cli pushflow_warnings)
