# pushflow-code-labels: ground-truth code maps of a BOP dataset, the training labels of the zebrapose network.
add_executable(pushflow-code-labels code_labels_main.cpp)
target_link_libraries(pushflow-code-labels PRIVATE pushflow_surface_codes pushflow::pose_metrics opencv_imgcodecs pushflow_tool_cli pushflow_warnings)
