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
  bind_param("topic", &options_.topic, "geometry_msgs/Twist topic");
  bind_param("stop_on_close", &options_.stop_on_close, "publish a zero Twist when the graph ends");
}

Status RosCmdVelPublisherNode::open(Context& ctx) {
  PF_RETURN_IF_ERROR(acquire_session());
  PF_RETURN_IF_ERROR(cmd_vel_out_.advertise<geometry_msgs::Twist>(session(), "topic", options_.topic, queue_size()));
  ctx.log().info("publishing {} ({})", cmd_vel_out_.description(), session().master_uri());
  return Status::Ok();
}

Status RosCmdVelPublisherNode::process(ProcessContext& ctx) {
  auto twist = boost::make_shared<geometry_msgs::Twist>();
  PF_RETURN_IF_ERROR(ros_messages::to_ros_twist(*ctx.input(cmd_vel_), twist.get()));
  cmd_vel_out_.publish(twist);
  return Status::Ok();
}

Status RosCmdVelPublisherNode::close(Context& ctx) {
  if (options_.stop_on_close && cmd_vel_out_.advertised()) {
    cmd_vel_out_.publish(boost::make_shared<geometry_msgs::Twist>());
    // roscpp sends from its own threads and has no flush; shutting the publisher down at once can drop the stop.
    if (cmd_vel_out_.num_subscribers() > 0) std::this_thread::sleep_for(kStopFlushTime);
  }
  cmd_vel_out_.close(ctx);
  release_session();
  return Status::Ok();
}

}  // namespace pushflow::ros_cmd_vel_publisher
