// pose_error: see pose_error_node.h.
#include "pose_error_node.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pushflow {
namespace {

double yaw(const msg::Pose& p) {
  return yaw_of(quaternion_from_msg(p.orientation()).toRotationMatrix());
}

}  // namespace

PoseError::PoseError() {
  estimate_ = declare_input<msg::Pose>("estimate", "the pose under test, at its own timestamp; drives the node");
  truth_ = declare_input<msg::Pose>("truth", "ground truth at the estimate's time",
                                    InputWiring::latest_before().interpolated());
  error_ = declare_output<msg::Scalar>("translation_error_m", "|t_estimate - t_truth| per estimate, m");
  bind_param("planar", &options_.planar, "compare x, y and yaw only (pushing on a plane)");
}

Status PoseError::process(ProcessContext& ctx) {
  const msg::Pose& e = *ctx.input(estimate_);
  const msg::Pose& t = *ctx.input(truth_);
  const Eigen::Vector3d de(e.position().x() - t.position().x(), e.position().y() - t.position().y(),
                           options_.planar ? 0.0 : e.position().z() - t.position().z());
  const double translation = de.norm();
  const double rotation =
      options_.planar
          ? std::abs(wrap_angle(yaw(e) - yaw(t)))
          : quaternion_from_msg(e.orientation()).angularDistance(quaternion_from_msg(t.orientation()));
  if (!std::isfinite(translation) || !std::isfinite(rotation)) {
    ctx.log().warn("non-finite pose at stamp {} ns; skipped", ctx.stamp_ns());
    return Status::Ok();
  }
  sum_translation_ += translation;
  sum_rotation_ += rotation;
  max_translation_ = std::max(max_translation_, translation);
  max_rotation_ = std::max(max_rotation_, rotation);
  ++count_;
  msg::Scalar out;
  out.set_value(translation);
  ctx.emit(error_, std::move(out));
  return Status::Ok();
}

Status PoseError::close(Context& ctx) {
  if (count_ == 0) return Status::Ok();
  ctx.record_metric("translation_error_m", sum_translation_ / count_);
  ctx.record_metric("rotation_error_deg", sum_rotation_ / count_ * 180.0 / M_PI);
  ctx.record_metric("max_translation_error_m", max_translation_);
  ctx.record_metric("max_rotation_error_deg", max_rotation_ * 180.0 / M_PI);
  return Status::Ok();
}

}  // namespace pushflow
