#include "ros_cmd_vel_publisher_node.h"

#include <ros_messages/ros_messages.h>

#include <chrono>
#include <thread>

namespace pushflow::ros_cmd_vel_publisher {
namespace {

// How long close() leaves the final stop to reach the subscribers before the publisher goes.
constexpr std::chrono::milliseconds kStopFlushTime{200};

}  // namespace

RosCmdVelPublisherNode::RosCmdVelPublisherNode() {
  cmd_vel_ = declare_input<msg::Control>("cmd_vel", "commands (v m/s, w rad/s), each published as it arrives");
  bind_param("master_uri", &options_.session.master_uri, "ROS master, http://HOST:PORT; empty = $ROS_MASTER_URI");
  bind_param("master_timeout_s", &options_.session.master_timeout_s,
             "open() fails when no master answers within this, s", {0.01, 3600});
  bind_param("topic", &options_.topic, "geometry_msgs/Twist topic");
  bind_param("stop_on_close", &options_.stop_on_close, "publish a zero Twist when the graph ends");
}

Status RosCmdVelPublisherNode::open(Context& ctx) {
  PF_CHECK(!options_.topic.empty()) << "topic: empty; name the geometry_msgs/Twist topic";
  PF_RETURN_IF_ERROR(ros_bridge::RosSession::acquire(options_.session, &session_));
  publisher_ = session_->handle().advertise<geometry_msgs::Twist>(options_.topic, 10);
  PF_CHECK(publisher_) << "cannot advertise " << options_.topic;
  published_ = 0;
  ctx.log().info("publishing geometry_msgs/Twist on {} ({})", options_.topic, session_->master_uri());
  return Status::Ok();
}

Status RosCmdVelPublisherNode::process(ProcessContext& ctx) {
  geometry_msgs::Twist twist;
  PF_RETURN_IF_ERROR(ros_messages::to_ros_twist(*ctx.input(cmd_vel_), &twist));
  publisher_.publish(twist);
  ++published_;
  return Status::Ok();
}

Status RosCmdVelPublisherNode::close(Context& ctx) {
  if (options_.stop_on_close && publisher_) {
    publisher_.publish(geometry_msgs::Twist());
    // roscpp sends from its own threads and has no flush; shutting the publisher down at once can drop the stop.
    if (publisher_.getNumSubscribers() > 0) std::this_thread::sleep_for(kStopFlushTime);
  }
  ctx.record_metric("cmd_vel_published", static_cast<double>(published_));
  publisher_.shutdown();
  session_.reset();
  return Status::Ok();
}

}  // namespace pushflow::ros_cmd_vel_publisher
