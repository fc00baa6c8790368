# Built only where ROS 1 and topic_tools are found (plugins/lib/ros_bridge: target pushflow::ros_source).
if(NOT TARGET pushflow::ros_source)
  return()
endif()
pushflow_add_plugin(NAME ros_odometry_source NODE_SOURCES ros_odometry_source_node.cpp
  LIBS pushflow::ros_source pushflow::ros_messages
  TEST ros_odometry_source_test.cpp TEST_LIBS pushflow::ros_testing)
