# The node's logic is a static library so the unit test can drive it without loading the plugin.
add_library(pushflow_pose_overlay_core STATIC
  overlay_drawing.cpp
  pose_overlay_node.cpp)
target_include_directories(pushflow_pose_overlay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushflow_pose_overlay_core
  PUBLIC pushflow::sdk pushflow_surface_codes opencv_imgproc opencv_imgcodecs
  PRIVATE pushflow_warnings)

pushflow_add_plugin(NAME pose_overlay SOURCES plugin.cpp LIBS pushflow_pose_overlay_core)

pushflow_add_test(NAME pose_overlay_test SOURCES pose_overlay_test.cpp LIBS pushflow_pose_overlay_core)
