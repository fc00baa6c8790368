# The one camera model (an ideal pinhole with its image size) and its reading from msg::CameraInfo.
add_library(pushflow_camera STATIC pinhole_camera.cpp)
add_library(pushflow::camera ALIAS pushflow_camera)
target_include_directories(pushflow_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_camera PUBLIC pushflow::sdk Eigen3::Eigen PRIVATE pushflow_warnings)
