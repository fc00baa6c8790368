#include "filters/pose_velocity.h"

#include <cmath>

namespace pushflow::filters {

PoseVelocity::PoseVelocity(double window_s) : window_ns_(static_cast<int64_t>(std::llround(window_s * 1e9))) {}

bool PoseVelocity::add(int64_t t_ns, const PlanarPose& pose) {
  if (!poses_.empty() && t_ns <= poses_.back().t_ns) return false;
  poses_.push_back({t_ns, pose});
  // Keep the newest pose older than the window too: the span is then the window or just over it, never shorter.
  while (poses_.size() > 2 && t_ns - poses_[1].t_ns >= window_ns_) poses_.pop_front();
  return true;
}

PlanarVelocity PoseVelocity::velocity() const {
  if (poses_.size() < 2) return {};
  const Stamped& first = poses_.front();
  const Stamped& last = poses_.back();
  const double dt_s = static_cast<double>(last.t_ns - first.t_ns) * 1e-9;
  const PlanarPose& now = last.pose;
  const PlanarPose& before = first.pose;
  PlanarVelocity out;
  out.v_mps = ((now.x - before.x) * std::cos(now.theta) + (now.y - before.y) * std::sin(now.theta)) / dt_s;
  out.w_radps = wrap_angle(now.theta - before.theta) / dt_s;
  return out;
}

}  // namespace pushflow::filters
