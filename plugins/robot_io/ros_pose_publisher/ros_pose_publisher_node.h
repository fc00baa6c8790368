#pragma once
// ros_pose_publisher: a pose stream of the graph (a robot, a box estimate, a prediction) to ROS, as
// geometry_msgs/PoseStamped, nav_msgs/Odometry (pose only) or one transform of a tf2_msgs/TFMessage.
//
//   pose (Pose, T_parent_child) --> [ ros_pose_publisher ] --> topic (PoseStamped | Odometry | TFMessage)
//
// Stamps: the pose's graph stamp plus the ROS time at graph time 0 (ros_bridge/ros_session.h); a prediction's
// stamp (the time it is valid at) travels as it is. Frame ids are the pose's (header.frame_id is the parent; the
// child frame goes into Odometry and TF, and is dropped by PoseStamped, which has none).
//
// Errors: an empty topic fails open(); a pose that does not convert (not finite, a quaternion that is not a
// rotation) is an error of that firing and is not sent. Metric at close: pose_published.
//
// Example config:
//   node { name: "pose_out" plugin: "ros_pose_publisher" param { key: "topic" value: "/pushflow/object_pose" }
//          input { port: "pose" from: "pnp.object_pose" } }

#include <pushflow/pushflow.h>
#include <ros_bridge/bridge_node.h>
#include <ros_bridge/publication.h>

#include <string>

namespace pushflow::ros_pose_publisher {

struct RosPosePublisherOptions {
  std::string topic;  // required
  ros_bridge::PoseMessage message = ros_bridge::PoseMessage::kPoseStamped;
};

class RosPosePublisherNode : public ros_bridge::BridgeNode {
 public:
  RosPosePublisherNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  RosPosePublisherOptions options_;
  InputPort<msg::Pose> pose_;
  ros_bridge::Publication pose_out_{"pose"};
};

}  // namespace pushflow::ros_pose_publisher
