# ROS 1 messages <-> the project's messages (images, camera info, poses, odometry, IMU, TF, commands): built only where
# ROS is found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
add_library(pushflow_ros_messages STATIC stamps.cpp images.cpp geometry.cpp base_sensors.cpp bag_topics.cpp
  bag_reader.cpp)
add_library(pushflow::ros_messages ALIAS pushflow_ros_messages)
target_include_directories(pushflow_ros_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_ros_messages PUBLIC pushflow::sdk pushflow::ros Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc pushflow_warnings)

pushflow_add_test(NAME ros_messages_test SOURCES ros_messages_test.cpp LIBS pushflow_ros_messages)
