#pragma once
// Angle helpers shared by the planar filters. Every heading that enters or leaves a filter goes through
// wrap_angle, so comparisons never see a 2*pi jump.

#include <optional>

namespace pushflow::filters {

// The same angle in [-pi, pi).
double wrap_angle(double angle_rad);

// The yaw (rotation about the world z axis, Z-Y-X convention) of the rotation given by a quaternion, which need not
// be unit length. Returns nullopt when the quaternion has a non-finite component or is (close to) zero, i.e. when it
// does not describe a rotation at all.
std::optional<double> yaw_from_quaternion(double w, double x, double y, double z);

}  // namespace pushflow::filters
