#pragma once
// Planar geometry shared by plugins, plugin libraries and tools: the planar pose type, angle wrapping and the yaw
// of a 3-D rotation.
//
// Why here: the users span the SDK's whole reach (the push driver and trajectory plot plugins, the filters, PNN and
// simulation libraries, the trainers), and the one place all of them already see is the SDK's include folder. The
// header needs Eigen only (no messages, no logging, nothing to link), so a library that uses just these helpers
// does not pull in the node API. The conversions from messages (and the check that a message quaternion is a
// rotation) are in pushflow/pose_conversions.h, which includes this header.
//
// Conventions: angles in radians, counter-clockwise about the world z axis; yaw is the Z of a Z-Y-X (yaw, pitch,
// roll) decomposition, i.e. the heading of the rotated x axis projected on the x-y plane.

#include <Eigen/Geometry>

#include <cmath>

namespace pushflow {

// A pose in the plane of the floor: position (m) and heading (rad) in the frame the user names (usually W).
struct PlanarPose {
  double x = 0, y = 0;  // m
  double theta = 0;     // rad, counter-clockwise from the frame's x axis
};

namespace internal {
template <class T>
T wrap_angle(T angle_rad) {
  constexpr T kPi = static_cast<T>(M_PI);
  constexpr T kTwoPi = static_cast<T>(2.0 * M_PI);
  // remainder() gives [-pi, pi]; folding +pi onto -pi makes the interval half-open and the result unique.
  T wrapped = std::remainder(angle_rad, kTwoPi);
  if (wrapped >= kPi) wrapped -= kTwoPi;
  return wrapped;
}
}  // namespace internal

// The same angle in [-pi, pi): +pi (and every odd multiple of pi) maps to -pi. An angle already inside the range is
// returned unchanged, bit for bit. NaN and infinities give NaN.
// The float overload computes in float with pi rounded to float (3.14159274f), as the PNN's float states need.
inline double wrap_angle(double angle_rad) { return internal::wrap_angle(angle_rad); }
inline float wrap_angle(float angle_rad) { return internal::wrap_angle(angle_rad); }

// The yaw of rotation matrix R (world from body): atan2(R(1,0), R(0,0)), in [-pi, pi]. R must be a rotation; the
// result is undefined (any value) when the body x axis is vertical, where yaw is not defined.
inline double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// The yaw of the rotation given by quaternion q, which need not be unit length: the usual formula divided through
// by |q|^2, so q and any positive or negative multiple of it give the same yaw. For unit q it equals
// yaw_of(q.toRotationMatrix()) up to rounding. q must be finite and non-zero (see is_rotation in
// pose_conversions.h for messages); a zero q gives 0.
inline double yaw_of(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double norm_sq = w * w + x * x + y * y + z * z;
  return std::atan2(2.0 * (w * z + x * y), norm_sq - 2.0 * (y * y + z * z));
}

}  // namespace pushflow
