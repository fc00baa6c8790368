#include "ros_odometry_source_node.h"

#include <pushflow/frames.h>
#include <ros_messages/ros_messages.h>

#include <ros/message_traits.h>

namespace pushflow::ros_odometry_source {

RosOdometrySourceNode::RosOdometrySourceNode() {
  odometry_ = declare_output<msg::Odometry>(
      "odometry", "T_frame_child as x, y, yaw, the twist's v and w, the planar covariances; at each odometry message");
  imu_ = declare_output<msg::Imu>("imu", "angular velocity and the variance of its z, at each IMU message");
  RosOdometrySourceOptions& o = options_;
  bind_required_param("odometry_topic", &o.odometry_topic,
                      "nav_msgs/Odometry topic of the wheel odometry (a Husky: /husky_velocity_controller/odom)");
  bind_param("imu_topic", &o.imu_topic, "sensor_msgs/Imu topic of the gyro (a Husky: /imu/data); empty = none");
  bind_param("frame_id", &o.frame_id,
             std::string("header.frame_id of the odometry (") + frames::kOdom + ": where the base started); empty = "
             "the message's");
  bind_param("child_frame_id", &o.child_frame_id,
             "child_frame_id of the odometry (R, the base); empty = the message's");
  bind_param("imu_frame_id", &o.imu_frame_id,
             "header.frame_id of the IMU readings (R: the gyro's axes taken as the base's); empty = the message's");
}

Status RosOdometrySourceNode::open(Context& ctx) {
  odometry_messages_.clear();
  imu_messages_.clear();
  PF_RETURN_IF_ERROR(acquire_session());
  PF_RETURN_IF_ERROR(subscribe(ctx, &odometry_topic_,
                               {"odometry", "odometry_topic", options_.odometry_topic,
                                ros::message_traits::datatype<nav_msgs::Odometry>()},
                               [this](const topic_tools::ShapeShifter& m) { on_odometry(m); }));
  if (options_.imu_topic.empty()) return Status::Ok();
  return subscribe(ctx, &imu_topic_,
                   {"imu", "imu_topic", options_.imu_topic, ros::message_traits::datatype<sensor_msgs::Imu>()},
                   [this](const topic_tools::ShapeShifter& m) { on_imu(m); });
}

void RosOdometrySourceNode::on_odometry(const topic_tools::ShapeShifter& message) {
  const auto m = odometry_topic_.read<nav_msgs::Odometry>(message);
  if (!m) return;
  msg::Odometry odometry;
  const Status status = ros_messages::from_ros_odometry(*m, odometry_topic_.topic(), &odometry);
  if (!status.ok()) {
    odometry_topic_.reject("unreadable", status.message());
    return;
  }
  int64_t stamp_ns = 0;
  if (!source_graph_ns(odometry_topic_, odometry.header().stamp_ns(), &stamp_ns)) return;
  if (!options_.frame_id.empty()) odometry.mutable_header()->set_frame_id(options_.frame_id);
  if (!options_.child_frame_id.empty()) odometry.set_child_frame_id(options_.child_frame_id);
  odometry_messages_.emplace_back(stamp_ns, std::move(odometry));
}

void RosOdometrySourceNode::on_imu(const topic_tools::ShapeShifter& message) {
  const auto m = imu_topic_.read<sensor_msgs::Imu>(message);
  if (!m) return;
  msg::Imu imu;
  const Status status = ros_messages::from_ros_imu(*m, imu_topic_.topic(), &imu);
  if (!status.ok()) {
    imu_topic_.reject("unreadable", status.message());
    return;
  }
  int64_t stamp_ns = 0;
  if (!source_graph_ns(imu_topic_, imu.header().stamp_ns(), &stamp_ns)) return;
  if (!options_.imu_frame_id.empty()) imu.mutable_header()->set_frame_id(options_.imu_frame_id);
  imu_messages_.emplace_back(stamp_ns, std::move(imu));
}

Status RosOdometrySourceNode::process(ProcessContext& ctx) {
  const Status heard = take_arrived(ctx);
  for (auto& [stamp_ns, odometry] : odometry_messages_) ctx.emit(odometry_, std::move(odometry), stamp_ns);
  for (auto& [stamp_ns, imu] : imu_messages_) ctx.emit(imu_, std::move(imu), stamp_ns);
  odometry_messages_.clear();
  imu_messages_.clear();
  schedule_next_poll(ctx);
  return heard;
}

Status RosOdometrySourceNode::close(Context& ctx) {
  close_subscriptions(ctx);
  release_session();
  return Status::Ok();
}

}  // namespace pushflow::ros_odometry_source
