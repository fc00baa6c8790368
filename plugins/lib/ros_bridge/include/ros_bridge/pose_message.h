#pragma once
// The ROS messages a pose travels in, both ways (ros_pose_source, ros_pose_publisher): geometry_msgs/PoseStamped,
// nav_msgs/Odometry (its pose) or one transform of a tf2_msgs/TFMessage. BridgeNode::bind_pose_message declares
// the parameter that picks one ("pose_stamped", "odometry", "tf").

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/message_traits.h>
#include <tf2_msgs/TFMessage.h>

#include <string>

namespace pushflow::ros_bridge {

enum class PoseMessage { kPoseStamped, kOdometry, kTf };

// The ROS type name, e.g. "geometry_msgs/PoseStamped".
inline std::string datatype_of(PoseMessage message) {
  switch (message) {
    case PoseMessage::kPoseStamped: return ros::message_traits::datatype<geometry_msgs::PoseStamped>();
    case PoseMessage::kOdometry: return ros::message_traits::datatype<nav_msgs::Odometry>();
    case PoseMessage::kTf: return ros::message_traits::datatype<tf2_msgs::TFMessage>();
  }
  return "";
}

}  // namespace pushflow::ros_bridge
