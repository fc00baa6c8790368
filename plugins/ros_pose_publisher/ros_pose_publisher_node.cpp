#include "ros_pose_publisher_node.h"

#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>

namespace pushflow::ros_pose_publisher {

RosPosePublisherNode::RosPosePublisherNode() {
  pose_ = declare_input<msg::Pose>("pose", "poses to publish, each as it arrives");
  RosPosePublisherOptions& o = options_;
  bind_param("master_uri", &o.session.master_uri, "ROS master, http://HOST:PORT; empty = $ROS_MASTER_URI");
  bind_param("master_timeout_s", &o.session.master_timeout_s, "open() fails when no master answers within this, s",
             {0.01, 3600});
  bind_required_param("topic", &o.topic, "the ROS topic");
  bind_choice("message", &o.message,
              {{"pose_stamped", PoseMessage::kPoseStamped}, {"odometry", PoseMessage::kOdometry},
               {"tf", PoseMessage::kTf}},
              "geometry_msgs/PoseStamped, nav_msgs/Odometry (pose, zero twist) or tf2_msgs/TFMessage (one transform)");
}

Status RosPosePublisherNode::open(Context& ctx) {
  PF_CHECK(!options_.topic.empty()) << "topic: empty; name the ROS topic";
  PF_RETURN_IF_ERROR(ros_bridge::RosSession::acquire(options_.session, &session_));
  ros::NodeHandle& nh = session_->handle();
  switch (options_.message) {
    case PoseMessage::kPoseStamped: publisher_ = nh.advertise<geometry_msgs::PoseStamped>(options_.topic, 10); break;
    case PoseMessage::kOdometry: publisher_ = nh.advertise<nav_msgs::Odometry>(options_.topic, 10); break;
    case PoseMessage::kTf: publisher_ = nh.advertise<tf2_msgs::TFMessage>(options_.topic, 10); break;
  }
  PF_CHECK(publisher_) << "cannot advertise " << options_.topic;
  published_ = 0;
  ctx.log().info("publishing poses on {} ({})", options_.topic, session_->master_uri());
  return Status::Ok();
}

Status RosPosePublisherNode::process(ProcessContext& ctx) {
  msg::Pose pose = *ctx.input(pose_);
  PF_RETURN_IF_ERROR(check_pose(pose, "pose"));
  pose.mutable_header()->set_stamp_ns(ctx.stamp_ns() + session_->graph_start_ros_ns(ctx.now_ns()));
  switch (options_.message) {
    case PoseMessage::kPoseStamped: {
      auto out = boost::make_shared<geometry_msgs::PoseStamped>();
      PF_RETURN_IF_ERROR(ros_messages::to_ros_pose(pose, out.get()));
      publisher_.publish(out);
      break;
    }
    case PoseMessage::kOdometry: {
      auto out = boost::make_shared<nav_msgs::Odometry>();
      PF_RETURN_IF_ERROR(ros_messages::to_ros_odometry(pose, out.get()));
      publisher_.publish(out);
      break;
    }
    case PoseMessage::kTf: {
      auto out = boost::make_shared<tf2_msgs::TFMessage>();
      PF_RETURN_IF_ERROR(ros_messages::append_ros_transform(pose, out.get()));
      publisher_.publish(out);
      break;
    }
  }
  ++published_;
  return Status::Ok();
}

Status RosPosePublisherNode::close(Context& ctx) {
  ctx.record_metric("poses_published", static_cast<double>(published_));
  publisher_.shutdown();
  session_.reset();
  return Status::Ok();
}

}  // namespace pushflow::ros_pose_publisher
