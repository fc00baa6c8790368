#pragma once
// ros_pose_source: one ROS 1 pose topic into the graph, as a source node: a robot's or a box's motion-capture pose
// (OptiTrack through vrpn_client_ros), a localizer's odometry, one frame of tf, or another pushflow process's
// ros_pose_publisher.
//
//   topic (geometry_msgs/PoseStamped | nav_msgs/Odometry | tf2_msgs/TFMessage) --> pose (Pose T_frame_child)
//
// Each pose is stamped with its message's header stamp in graph time (ros_bridge/ros_session.h: graph = ROS - ROS
// time at graph time 0); use the WALL clock. Frames: header.frame_id is frame_id (the ROS frame, e.g. OptiTrack's
// "world", is the graph's W) and child_frame_id the graph's name of what the pose is of (R, O). Odometry's twist is
// not read: pose_velocity turns a robot's poses into its state.
//
// Rejected (counted in pose_rejected, logged once per reason with the topic, not emitted): a message of another
// type than `message` says, one that does not convert (a quaternion that is not a rotation, non-finite numbers)
// and one stamped before the graph started. A tf message without the tf_child_frame transform is not for this
// node and is passed over. Timestamp order is the executor's: it drops a packet older than the last on its port
// and counts it.
//
// Example config:
//   executor { clock: WALL }
//   node { name: "robot" plugin: "ros_pose_source"
//          param { key: "topic" value: "/vrpn_client_node/husky/pose" } param { key: "child_frame_id" value: "R" } }

#include <pushflow/pushflow.h>
#include <ros_bridge/source_node.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::ros_pose_source {

struct RosPoseSourceOptions {
  std::string topic;           // required
  ros_bridge::PoseMessage message = ros_bridge::PoseMessage::kPoseStamped;
  std::string child_frame_id;  // required: the graph's name of the frame the pose is of (R, O)
  std::string frame_id = "W";  // written as header.frame_id; empty = the ROS message's
  std::string tf_child_frame;   // tf only: the child frame of the transform to take; empty = child_frame_id
  std::string tf_parent_frame;  // tf only: the parent frame it must have; empty = any
};

class RosPoseSourceNode : public ros_bridge::SourceNode {
 public:
  RosPoseSourceNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  void on_message(const topic_tools::ShapeShifter& message);
  // The pose in the message, stamps as ROS's; false when it has none for this node (rejected when bad).
  bool read_pose(const topic_tools::ShapeShifter& message, msg::Pose* pose);

  RosPoseSourceOptions options_;
  OutputPort<msg::Pose> pose_;

  // Run state (from open()).
  ros_bridge::Subscription topic_;
  std::vector<std::pair<int64_t, msg::Pose>> poses_;  // arrived since the last tick, with their graph stamps
};

}  // namespace pushflow::ros_pose_source
