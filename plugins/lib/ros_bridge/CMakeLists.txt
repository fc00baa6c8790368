# What the ROS topic bridge plugins share: the process's ROS node (ros_bridge/ros_session.h) and, for tests, a
# rosmaster started on a free port (ros_bridge/testing/rosmaster.h, target pushflow::ros_testing). Built only where
# ROS 1 is found (cmake/pushflow_ros.cmake).
if(NOT PUSHFLOW_HAVE_ROS)
  return()
endif()

add_library(pushflow_ros_bridge STATIC ros_session.cpp)
# Included as "ros_bridge/<header>.h" (include/ros_bridge/).
add_library(pushflow::ros_bridge ALIAS pushflow_ros_bridge)
target_include_directories(pushflow_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_ros_bridge PUBLIC pushflow::sdk pushflow::ros PRIVATE pushflow_warnings)

if(PUSHFLOW_BUILD_TESTS)
  add_library(pushflow_ros_testing STATIC testing/rosmaster.cpp)
  add_library(pushflow::ros_testing ALIAS pushflow_ros_testing)
  target_include_directories(pushflow_ros_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
  target_link_libraries(pushflow_ros_testing PUBLIC pushflow::sdk GTest::gtest PRIVATE pushflow_warnings)
  pushflow_add_test(NAME ros_bridge_test SOURCES ros_bridge_test.cpp
    LIBS pushflow_ros_bridge pushflow_ros_testing LABELS ros)
endif()
