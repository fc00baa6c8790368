# Regenerates plugins/assets/{box_texture.png, obj_000001.ply}, or makes them for a box of another size.
add_executable(make_box_assets make_box_assets.cpp)
target_link_libraries(make_box_assets PRIVATE pushflow_sim opencv_imgcodecs pushflow_tool_cli pushflow_warnings)
