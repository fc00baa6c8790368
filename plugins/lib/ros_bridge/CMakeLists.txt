# What the ROS bridge plugins share: the process's ROS node (ros_bridge/ros_session.h), the base of every bridge
# node (bridge_node.h: master and queue parameters), advertised topics (publication.h) and, for the sources,
# subscriptions that see messages of any type (subscription.h, source_node.h: target pushflow::ros_source, built
# where topic_tools is found) and, for tests, a rosmaster started on a free port and a source node ticked in real
# time (ros_bridge/testing/rosmaster.h, ticked_source.h: target pushflow::ros_testing). Built only where ROS 1 is
# found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()

add_library(pushflow_ros_bridge STATIC ros_session.cpp bridge_node.cpp publication.cpp)
# Included as "ros_bridge/<header>.h" (include/ros_bridge/).
add_library(pushflow::ros_bridge ALIAS pushflow_ros_bridge)
target_include_directories(pushflow_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_ros_bridge PUBLIC pushflow::sdk pushflow::ros PRIVATE pushflow_warnings)

# topic_tools (libtopic-tools-dev) has ShapeShifter, so that a message of the wrong type is seen and counted.
find_library(PUSHFLOW_ROS_LIB_topic_tools topic_tools)
find_path(PUSHFLOW_ROS_DIR_topic_tools topic_tools/shape_shifter.h)
if(PUSHFLOW_ROS_LIB_topic_tools AND PUSHFLOW_ROS_DIR_topic_tools)
  add_library(pushflow_ros_source STATIC subscription.cpp source_node.cpp)
  add_library(pushflow::ros_source ALIAS pushflow_ros_source)
  target_link_libraries(pushflow_ros_source PUBLIC pushflow_ros_bridge ${PUSHFLOW_ROS_LIB_topic_tools}
    PRIVATE pushflow_warnings)
else()
  message(STATUS "pushflow: the ROS source plugins are not built: topic_tools missing (libtopic-tools-dev)")
endif()

if(PUSHFLOW_BUILD_TESTS)
  add_library(pushflow_ros_testing STATIC testing/rosmaster.cpp)
  add_library(pushflow::ros_testing ALIAS pushflow_ros_testing)
  target_include_directories(pushflow_ros_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
  target_link_libraries(pushflow_ros_testing PUBLIC pushflow_ros_bridge GTest::gtest PRIVATE pushflow_warnings)
  pushflow_add_test(NAME ros_bridge_test SOURCES ros_bridge_test.cpp
    LIBS pushflow_ros_bridge pushflow_ros_testing LABELS ros)
endif()
