# Plays a ROS 1 bag into a graph: built only where ROS is found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()
pushflow_add_plugin(NAME rosbag_source NODE_SOURCES rosbag_source_node.cpp LIBS pushflow::ros_messages
  TEST rosbag_source_test.cpp)
