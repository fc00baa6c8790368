#pragma once
// A box prediction carried to a frame's time on the robot's motion. The loop predicts the box for the next control
// step (predictor: command stamp + dt), and a new prediction comes only with a new pose. After frames that brought
// none (dropped, or too poor to pass), the latest prediction is older than the frame, and the robot has moved on
// since: while it pushes, the box rides on its bumper. So the prediction is moved with the robot from the time it
// was made for to the frame's time,
//
//   T_W_O(t_frame) = T_W_R(t_frame) T_W_R(t_prediction)^-1 T_W_O(t_prediction),
//
// with the robot's poses from the frames' own cameras (T_W_R = T_W_C T_R_C^-1, pushflow/image.h). A robot that
// stands still leaves the prediction where it is.

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace pushflow::roi {

class RobotMotion {
 public:
  // Poses older than horizon_s before the newest are forgotten.
  explicit RobotMotion(double horizon_s = 3.0) : horizon_ns_(static_cast<int64_t>(horizon_s * 1e9)) {}

  // The robot's pose from a frame's camera (T_W_C and T_R_C); frames without T_W_C, malformed ones, and stamps
  // not after the newest are ignored.
  void add_frame(int64_t stamp_ns, const msg::CameraInfo& camera);
  void add(int64_t stamp_ns, const Eigen::Isometry3d& T_W_R);

  // T_W_R at stamp_ns: interpolated between the poses around it, the newest one after it; none before the oldest.
  std::optional<Eigen::Isometry3d> at(int64_t stamp_ns) const;

  // T_W_O, predicted for from_ns, carried to to_ns; unchanged where the poses do not reach back to from_ns.
  Eigen::Isometry3d carry(const Eigen::Isometry3d& T_W_O, int64_t from_ns, int64_t to_ns) const;

  void clear() { poses_.clear(); }

 private:
  int64_t horizon_ns_;
  std::deque<std::pair<int64_t, Eigen::Isometry3d>> poses_;  // by stamp, increasing
};

}  // namespace pushflow::roi
