# ROS 1 (Debian 12's roscpp/rosbag 1.15 packages): found, never required. Sets PUSHFLOW_HAVE_ROS and, when ON, the
# imported target pushflow::ros (headers of roscpp, rosbag and the sensor/geometry/nav/tf2 messages, and the
# libraries they link). The ROS plugins and libraries add themselves only when PUSHFLOW_HAVE_ROS is ON, so the rest
# of the project builds where ROS is missing.
#
# Found by find_path/find_library rather than pkg-config: Debian's rosbag_storage.pc requires a pluginlib.pc that
# no package ships. Debian's rosbag headers include ROS 2's pluginlib/class_loader, whose headers sit one folder
# deeper (/usr/include/pluginlib/pluginlib/...), so those folders are include directories too.

option(PUSHFLOW_WITH_ROS "Build the ROS 1 plugins (bag replay and recording, topic bridge) where ROS is found" ON)
set(PUSHFLOW_HAVE_ROS OFF)
set(pushflow_ros_missing)

if(PUSHFLOW_WITH_ROS)
  # header -> what provides it (Debian package), for the configure message.
  set(pushflow_ros_headers
    "ros/time.h|libroscpp-dev"
    "ros/ros.h|libroscpp-dev"
    "rosbag/bag.h|librosbag-dev"
    "rosbag/view.h|librosbag-dev"
    "sensor_msgs/Image.h|libsensor-msgs-dev"
    "sensor_msgs/CameraInfo.h|libsensor-msgs-dev"
    "geometry_msgs/PoseStamped.h|libgeometry-msgs-dev"
    "geometry_msgs/Twist.h|libgeometry-msgs-dev"
    "nav_msgs/Odometry.h|libnav-msgs-dev"
    "tf2_msgs/TFMessage.h|libtf2-msgs-dev"
    "console_bridge/console.h|libconsole-bridge-dev")
  set(pushflow_ros_include_dirs)
  foreach(entry ${pushflow_ros_headers})
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 header)
    list(GET entry 1 package)
    string(MAKE_C_IDENTIFIER "${header}" var)
    find_path(PUSHFLOW_ROS_DIR_${var} ${header})
    if(PUSHFLOW_ROS_DIR_${var})
      list(APPEND pushflow_ros_include_dirs ${PUSHFLOW_ROS_DIR_${var}})
    else()
      list(APPEND pushflow_ros_missing "${header} (${package})")
    endif()
  endforeach()
  # rosbag/bag.h includes <pluginlib/class_loader.hpp>, which includes class_loader, rcpputils, rcutils and
  # ament_index_cpp headers from their nested folders.
  foreach(entry "pluginlib|class_loader.hpp" "class_loader|class_loader.hpp" "rcpputils|shared_library.hpp"
                "rcutils|types.h" "ament_index_cpp|get_package_prefix.hpp")
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 nested)
    list(GET entry 1 header)
    find_path(PUSHFLOW_ROS_NESTED_${nested} ${nested}/${header} PATH_SUFFIXES ${nested})
    if(PUSHFLOW_ROS_NESTED_${nested})
      list(APPEND pushflow_ros_include_dirs ${PUSHFLOW_ROS_NESTED_${nested}})
    else()
      list(APPEND pushflow_ros_missing "${nested}/${header}")
    endif()
  endforeach()

  set(pushflow_ros_libraries)
  foreach(lib roscpp rosbag rosbag_storage roslz4 roscpp_serialization rostime cpp_common rosconsole xmlrpcpp
              console_bridge)
    find_library(PUSHFLOW_ROS_LIB_${lib} ${lib})
    if(PUSHFLOW_ROS_LIB_${lib})
      list(APPEND pushflow_ros_libraries ${PUSHFLOW_ROS_LIB_${lib}})
    else()
      list(APPEND pushflow_ros_missing "lib${lib}.so")
    endif()
  endforeach()
  find_package(Boost QUIET COMPONENTS filesystem system)
  if(NOT Boost_FOUND)
    list(APPEND pushflow_ros_missing "Boost filesystem/system (libboost-filesystem-dev)")
  endif()

  if(NOT pushflow_ros_missing)
    set(PUSHFLOW_HAVE_ROS ON)
    list(REMOVE_DUPLICATES pushflow_ros_include_dirs)
    add_library(pushflow_ros INTERFACE IMPORTED GLOBAL)
    add_library(pushflow::ros ALIAS pushflow_ros)
    # Imported include directories are system directories: ROS headers' warnings do not fail -Werror builds.
    set_target_properties(pushflow_ros PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${pushflow_ros_include_dirs}"
      INTERFACE_LINK_LIBRARIES "${pushflow_ros_libraries};Boost::filesystem;Boost::system")
  endif()
endif()

if(PUSHFLOW_HAVE_ROS)
  message(STATUS "pushflow: ROS 1 found: the ROS plugins (rosbag_source, rosbag_recorder, bridges) are built")
elseif(NOT PUSHFLOW_WITH_ROS)
  message(STATUS "pushflow: ROS 1 plugins off (PUSHFLOW_WITH_ROS=OFF)")
else()
  string(REPLACE ";" ", " pushflow_ros_missing_text "${pushflow_ros_missing}")
  message(STATUS "pushflow: ROS 1 not found, the ROS plugins are not built; missing: ${pushflow_ros_missing_text}")
endif()
