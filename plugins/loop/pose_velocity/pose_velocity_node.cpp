#include "pose_velocity_node.h"

#include <pushflow/pose_conversions.h>

namespace pushflow::pose_velocity {

PoseVelocityNode::PoseVelocityNode() {
  robot_pose_ = declare_input<msg::Pose>("robot_pose", "T_W_R; drives the node");
  robot_state_ = declare_output<msg::RobotState>(
      "robot_state", "planar robot state in the pose's frame: its x, y, yaw, and v, w over window_s");
  bind_param("window_s", &options_.window_s, "velocities are differences over this span of poses, s", {1e-3, 10});
}

Status PoseVelocityNode::open(Context& ctx) {
  (void)ctx;
  velocity_.emplace(options_.window_s);
  repeated_stamps_ = 0;
  return Status::Ok();
}

Status PoseVelocityNode::process(ProcessContext& ctx) {
  const msg::Pose& pose = *ctx.input(robot_pose_);
  PF_RETURN_IF_ERROR(check_pose(pose, "robot_pose"));
  const PlanarPose planar{pose.position().x(), pose.position().y(), yaw_of(quaternion_from_msg(pose.orientation()))};
  if (!velocity_->add(ctx.stamp_ns(), planar)) {
    ++repeated_stamps_;
    return Status::Ok();
  }
  const filters::PlanarVelocity twist = velocity_->velocity();
  msg::RobotState state;
  state.mutable_header()->set_frame_id(pose.header().frame_id());
  state.set_x(planar.x);
  state.set_y(planar.y);
  state.set_theta(planar.theta);
  state.set_v(twist.v_mps);
  state.set_w(twist.w_radps);
  ctx.emit(robot_state_, std::move(state));
  return Status::Ok();
}

Status PoseVelocityNode::close(Context& ctx) {
  ctx.record_metric("repeated_stamps", static_cast<double>(repeated_stamps_));
  return Status::Ok();
}

}  // namespace pushflow::pose_velocity
