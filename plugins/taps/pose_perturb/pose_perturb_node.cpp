// pose_perturb: see pose_perturb_node.h.
#include "pose_perturb_node.h"

#include <Eigen/Geometry>

#include <cmath>

namespace pushflow {

PosePerturb::PosePerturb() {
  in_ = declare_input<msg::Pose>("pose", "the pose to perturb; drives the node");
  out_ = declare_output<msg::Pose>("pose", "the same pose with the errors added: same stamp, frame_id and child");
  bind_param("translation_sigma_m", &options_.translation_sigma_m, "position error per axis, standard deviation, m",
             {0.0, 10.0});
  bind_param("rotation_sigma_rad", &options_.rotation_sigma_rad,
             "rotation error per axis (rotation vector), standard deviation, rad", {0.0, 3.0});
  bind_param("planar", &options_.planar, "perturb x, y and the yaw about z only");
}

Status PosePerturb::open(Context& ctx) {
  rng_.seed(ctx.seed() ^ 0x9e3779b97f4a7c15ULL);
  poses_ = 0;
  translation_sum_m_ = rotation_sum_rad_ = 0;
  return Status::Ok();
}

Status PosePerturb::process(ProcessContext& ctx) {
  const msg::Pose& pose = *ctx.input(in_);
  Eigen::Isometry3d T;
  PF_RETURN_IF_ERROR(pose_from_msg(pose, "pose", &T));
  std::normal_distribution<double> t(0.0, options_.translation_sigma_m), r(0.0, options_.rotation_sigma_rad);
  Eigen::Vector3d dt(t(rng_), t(rng_), t(rng_)), dr(r(rng_), r(rng_), r(rng_));
  if (options_.planar) dt.z() = dr.x() = dr.y() = 0;
  const double angle = dr.norm();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, dr / angle).toRotationMatrix() * T.linear();
  T.translation() += dt;
  ++poses_;
  translation_sum_m_ += dt.norm();
  rotation_sum_rad_ += angle;
  ctx.emit(out_, pose_to_msg(T, pose.header().stamp_ns(), pose.header().frame_id(), pose.child_frame_id()));
  return Status::Ok();
}

Status PosePerturb::close(Context& ctx) {
  ctx.record_metric("poses", static_cast<double>(poses_));
  if (poses_ > 0) {
    ctx.record_metric("translation_error_mean_m", translation_sum_m_ / static_cast<double>(poses_));
    ctx.record_metric("rotation_error_mean_deg", rotation_sum_rad_ / static_cast<double>(poses_) * 180.0 / M_PI);
  }
  return Status::Ok();
}

}  // namespace pushflow
