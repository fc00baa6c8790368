# Built only where ROS 1 is found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
pushflow_add_plugin(NAME ros_image_publisher NODE_SOURCES ros_image_publisher_node.cpp
  LIBS pushflow::ros_bridge pushflow::ros_messages
  TEST ros_image_publisher_test.cpp TEST_LIBS pushflow::ros_testing)
