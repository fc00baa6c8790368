#pragma once
// ros_cmd_vel_publisher: the graph's differential-drive commands to a ROS robot, as geometry_msgs/Twist
// (linear.x = v, angular.z = w), by default on the Husky's /husky_velocity_controller/cmd_vel.
//
//   cmd_vel (Control) --> [ ros_cmd_vel_publisher ] --> /husky_velocity_controller/cmd_vel (geometry_msgs/Twist)
//
// Twist has no header: a command goes out when it arrives. The controller's final command (Control.final) is sent
// as it is (a stop) and, with stop_on_close, a zero Twist is sent when the graph ends, so the robot does not keep
// driving on its last command (the Husky's controller also stops by itself after its own cmd_vel timeout).
//
// Example config:
//   node { name: "drive" plugin: "ros_cmd_vel_publisher" input { port: "cmd_vel" from: "mppi.cmd_vel" } }

#include <pushflow/pushflow.h>
#include <ros_bridge/ros_session.h>

#include <ros/publisher.h>

#include <memory>
#include <string>

namespace pushflow::ros_cmd_vel_publisher {

struct RosCmdVelPublisherOptions {
  ros_bridge::SessionOptions session;  // master_uri, master_timeout_s
  std::string topic = "/husky_velocity_controller/cmd_vel";
  bool stop_on_close = true;  // publish a zero Twist when the graph ends
};

class RosCmdVelPublisherNode : public Node {
 public:
  RosCmdVelPublisherNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  RosCmdVelPublisherOptions options_;
  InputPort<msg::Control> cmd_vel_;
  std::shared_ptr<ros_bridge::RosSession> session_;
  ros::Publisher publisher_;
  int64_t published_ = 0;
};

}  // namespace pushflow::ros_cmd_vel_publisher
