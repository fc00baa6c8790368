#pragma once
// ros_odometry_source: a ROS 1 base's own sensors into the graph, as a source node: its wheel odometry (a Husky's
// /husky_velocity_controller/odom, or robot_localization's /odometry/filtered) and, optionally, its IMU's gyro
// (/imu/data), the inputs of odometry_ekf.
//
//   odometry_topic (nav_msgs/Odometry) --> odometry (Odometry: x, y, yaw, v, w and the planar covariances)
//   imu_topic (sensor_msgs/Imu, optional) --> imu (Imu: angular velocity and the variance of its z)
//
// Each packet is stamped with its message's header stamp in graph time (ros_bridge/ros_session.h); use the WALL
// clock. Frames: the odometry's header.frame_id is frame_id (odom, the frame that starts where the base starts) and
// its child_frame_id child_frame_id (R, the base); the IMU's header.frame_id is imu_frame_id (R: the gyro's axes
// taken as the base's, as a Husky's imu_link is mounted). Empty keeps the message's. The planar covariances are
// picked out of ROS's 6 x 6 ones (ros_messages.h); zeros become none, and odometry_ekf then uses its own.
//
// Rejected (counted in odometry_rejected / imu_rejected, logged once per reason with the topic, not emitted): a
// message of another type, one that does not convert (a quaternion that is not a rotation, non-finite numbers, a
// negative variance, an IMU message without angular velocity) and one stamped before the graph started. Timestamp
// order is the executor's. Either topic silent for silence_timeout_s stops the run with an error naming it.
//
// Example config (graphs/robot_husky_mocap_free.pbtxt):
//   executor { clock: WALL }
//   node { name: "base" plugin: "ros_odometry_source"
//          param { key: "odometry_topic" value: "/husky_velocity_controller/odom" }
//          param { key: "imu_topic" value: "/imu/data" } }
//   node { name: "localization" plugin: "odometry_ekf"
//          input { port: "odometry" from: "base.odometry" } input { port: "imu" from: "base.imu" } }

#include <pushflow/pushflow.h>
#include <ros_bridge/source_node.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::ros_odometry_source {

struct RosOdometrySourceOptions {
  std::string odometry_topic;  // required
  std::string imu_topic;       // empty = no IMU
  std::string frame_id = "odom";     // the odometry's header.frame_id; empty = the message's
  std::string child_frame_id = "R";  // the odometry's child_frame_id; empty = the message's
  std::string imu_frame_id = "R";    // the IMU's header.frame_id; empty = the message's
};

class RosOdometrySourceNode : public ros_bridge::SourceNode {
 public:
  RosOdometrySourceNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  void on_odometry(const topic_tools::ShapeShifter& message);
  void on_imu(const topic_tools::ShapeShifter& message);

  RosOdometrySourceOptions options_;
  OutputPort<msg::Odometry> odometry_;
  OutputPort<msg::Imu> imu_;

  // Run state (from open()).
  ros_bridge::Subscription odometry_topic_, imu_topic_;
  // Arrived since the last tick, with their graph stamps.
  std::vector<std::pair<int64_t, msg::Odometry>> odometry_messages_;
  std::vector<std::pair<int64_t, msg::Imu>> imu_messages_;
};

}  // namespace pushflow::ros_odometry_source
