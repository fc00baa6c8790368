# Built only where ROS 1 is found (cmake/pushflow_ros.cmake) and topic_tools (libtopic-tools-dev: ShapeShifter, so
# that a message of the wrong type is seen and counted) is there.
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
find_library(PUSHFLOW_ROS_LIB_topic_tools topic_tools)
find_path(PUSHFLOW_ROS_DIR_topic_tools topic_tools/shape_shifter.h)
if(NOT PUSHFLOW_ROS_LIB_topic_tools OR NOT PUSHFLOW_ROS_DIR_topic_tools)
  message(STATUS "pushflow: ros_subscriber not built: topic_tools missing (libtopic-tools-dev)")
  return()
endif()
pushflow_add_plugin(NAME ros_subscriber NODE_SOURCES ros_subscriber_node.cpp
  LIBS pushflow::ros_bridge pushflow::ros_messages ${PUSHFLOW_ROS_LIB_topic_tools}
  TEST ros_subscriber_test.cpp TEST_LIBS pushflow::ros_testing)
