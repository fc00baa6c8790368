#include "ros_pose_publisher_node.h"

#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>

namespace pushflow::ros_pose_publisher {

using ros_bridge::PoseMessage;

RosPosePublisherNode::RosPosePublisherNode() {
  pose_ = declare_input<msg::Pose>("pose", "poses to publish, each as it arrives");
  RosPosePublisherOptions& o = options_;
  bind_required_param("topic", &o.topic, "the ROS topic");
  bind_pose_message(&o.message, "what to send (Odometry: the pose, zero twist; tf: one transform)");
}

Status RosPosePublisherNode::open(Context& ctx) {
  const RosPosePublisherOptions& o = options_;
  PF_RETURN_IF_ERROR(acquire_session());
  switch (o.message) {
    case PoseMessage::kPoseStamped:
      PF_RETURN_IF_ERROR(pose_out_.advertise<geometry_msgs::PoseStamped>(session(), "topic", o.topic, queue_size()));
      break;
    case PoseMessage::kOdometry:
      PF_RETURN_IF_ERROR(pose_out_.advertise<nav_msgs::Odometry>(session(), "topic", o.topic, queue_size()));
      break;
    case PoseMessage::kTf:
      PF_RETURN_IF_ERROR(pose_out_.advertise<tf2_msgs::TFMessage>(session(), "topic", o.topic, queue_size()));
      break;
  }
  ctx.log().info("publishing {} ({})", pose_out_.description(), session().master_uri());
  return Status::Ok();
}

Status RosPosePublisherNode::process(ProcessContext& ctx) {
  msg::Pose pose = *ctx.input(pose_);
  PF_RETURN_IF_ERROR(check_pose(pose, "pose"));
  int64_t stamp_ns = 0;
  PF_RETURN_IF_ERROR(ros_stamp_ns(ctx, ctx.stamp_ns(), &stamp_ns));
  pose.mutable_header()->set_stamp_ns(stamp_ns);
  switch (options_.message) {
    case PoseMessage::kPoseStamped: {
      auto out = boost::make_shared<geometry_msgs::PoseStamped>();
      PF_RETURN_IF_ERROR(ros_messages::to_ros_pose(pose, out.get()));
      pose_out_.publish(out);
      break;
    }
    case PoseMessage::kOdometry: {
      auto out = boost::make_shared<nav_msgs::Odometry>();
      PF_RETURN_IF_ERROR(ros_messages::to_ros_odometry(pose, out.get()));
      pose_out_.publish(out);
      break;
    }
    case PoseMessage::kTf: {
      auto out = boost::make_shared<tf2_msgs::TFMessage>();
      PF_RETURN_IF_ERROR(ros_messages::append_ros_transform(pose, out.get()));
      pose_out_.publish(out);
      break;
    }
  }
  return Status::Ok();
}

Status RosPosePublisherNode::close(Context& ctx) {
  pose_out_.close(ctx);
  release_session();
  return Status::Ok();
}

}  // namespace pushflow::ros_pose_publisher
