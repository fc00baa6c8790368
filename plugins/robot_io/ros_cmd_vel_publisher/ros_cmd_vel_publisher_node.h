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
// Errors: an empty topic fails open(); a command that does not convert (non-finite) is an error of that firing and
// is not sent. Metric at close: cmd_vel_published (the final stop included).
//
// Example config:
//   node { name: "drive" plugin: "ros_cmd_vel_publisher" input { port: "cmd_vel" from: "mppi.cmd_vel" } }

#include <pushflow/pushflow.h>
#include <ros_bridge/bridge_node.h>
#include <ros_bridge/publication.h>

#include <string>

namespace pushflow::ros_cmd_vel_publisher {

struct RosCmdVelPublisherOptions {
  std::string topic = "/husky_velocity_controller/cmd_vel";
  bool stop_on_close = true;  // publish a zero Twist when the graph ends
};

class RosCmdVelPublisherNode : public ros_bridge::BridgeNode {
 public:
  RosCmdVelPublisherNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  RosCmdVelPublisherOptions options_;
  InputPort<msg::Control> cmd_vel_;
  ros_bridge::Publication cmd_vel_out_{"cmd_vel"};
};

}  // namespace pushflow::ros_cmd_vel_publisher
