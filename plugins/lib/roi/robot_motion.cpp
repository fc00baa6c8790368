#include "roi/robot_motion.h"

#include <algorithm>

namespace pushflow::roi {

void RobotMotion::add_frame(int64_t stamp_ns, const msg::CameraInfo& camera) {
  Eigen::Isometry3d T_W_C, T_R_C;
  if (!camera.has_t_w_c() || !camera_pose_from_msg(camera, &T_W_C).ok() ||
      !pose_from_msg(camera.t_r_c(), "camera T_R_C", &T_R_C).ok()) {
    return;
  }
  add(stamp_ns, T_W_C * T_R_C.inverse());
}

void RobotMotion::add(int64_t stamp_ns, const Eigen::Isometry3d& T_W_R) {
  if (!poses_.empty() && stamp_ns <= poses_.back().first) return;
  poses_.emplace_back(stamp_ns, T_W_R);
  while (poses_.front().first < stamp_ns - horizon_ns_) poses_.pop_front();
}

std::optional<Eigen::Isometry3d> RobotMotion::at(int64_t stamp_ns) const {
  if (poses_.empty() || stamp_ns < poses_.front().first) return std::nullopt;
  if (stamp_ns >= poses_.back().first) return poses_.back().second;
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), stamp_ns,
                                      [](int64_t t, const auto& pose) { return t < pose.first; });
  const auto& [t1, T1] = *after;
  const auto& [t0, T0] = *std::prev(after);
  const double s = static_cast<double>(stamp_ns - t0) / static_cast<double>(t1 - t0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(T0.linear()).slerp(s, Eigen::Quaterniond(T1.linear())).toRotationMatrix();
  T.translation() = (1.0 - s) * T0.translation() + s * T1.translation();
  return T;
}

Eigen::Isometry3d RobotMotion::carry(const Eigen::Isometry3d& T_W_O, int64_t from_ns, int64_t to_ns) const {
  const std::optional<Eigen::Isometry3d> from = at(from_ns), to = at(to_ns);
  if (!from || !to) return T_W_O;
  return *to * from->inverse() * T_W_O;
}

}  // namespace pushflow::roi
