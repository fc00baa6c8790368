# pushflow-contour-model: builds the region tracker's sparse viewpoint contour model (.pfcontour) of an object mesh.
add_executable(pushflow-contour-model contour_model_main.cpp)
target_link_libraries(pushflow-contour-model PRIVATE pushflow_region_tracking pushflow_model_card pushflow_tool_cli
  pushflow_warnings)
