#include "start_region_node.h"

namespace pushflow::start_region {

StartRegionNode::StartRegionNode() {
  robot_ = declare_input<msg::Pose>("robot_pose", "T_W_R; drives the node");
  prediction_ = declare_input<msg::Pose>("prediction", "the predictor's T_W_O (absent until the first)",
                                         InputWiring::latest_before().optional());
  out_ = declare_output<msg::Pose>("object_pose",
                                   "T_W_O: the start region until the first prediction, then each prediction");
  bind_param("box_in_robot_m", &options_.box_in_robot_m,
             "box centre in the robot frame at the start (x ahead, y left, z up), m", {-10, 10});
  bind_param("box_yaw_in_robot_rad", &options_.box_yaw_in_robot_rad,
             "box yaw relative to the robot at the start, rad", {-2 * M_PI, 2 * M_PI});
}

Status StartRegionNode::open(Context&) {
  const std::vector<double>& o = options_.box_in_robot_m;
  PF_CHECK(o.size() == 3) << "parameter 'box_in_robot_m' needs 3 values (x, y, z), got " << o.size();
  T_R_O_ = Eigen::Translation3d(o[0], o[1], o[2]) *
           Eigen::AngleAxisd(options_.box_yaw_in_robot_rad, Eigen::Vector3d::UnitZ());
  last_out_ns_ = INT64_MIN;
  return Status::Ok();
}

Status StartRegionNode::process(ProcessContext& ctx) {
  const msg::Pose* prediction = ctx.input(prediction_);
  const auto stamp = ctx.input_stamp_ns(prediction_);
  if (prediction && stamp) {
    if (*stamp > last_out_ns_) {
      ctx.emit(out_, *prediction, *stamp);
      last_out_ns_ = *stamp;
    }
    return Status::Ok();
  }
  const Eigen::Isometry3d T_W_O = pose_from_msg(*ctx.input(robot_)) * T_R_O_;
  ctx.emit(out_, pose_to_msg(T_W_O, ctx.stamp_ns(), frames::kWorld, frames::kObject));
  last_out_ns_ = ctx.stamp_ns();
  return Status::Ok();
}

}  // namespace pushflow::start_region
