#include "filters/angles.h"

#include <cmath>

namespace pushflow::filters {

double wrap_angle(double angle_rad) {
  // remainder() maps to [-pi, pi]; folding +pi onto -pi makes the interval half-open and the result unique.
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);
  if (wrapped >= M_PI) wrapped -= 2.0 * M_PI;
  return wrapped;
}

std::optional<double> yaw_from_quaternion(double w, double x, double y, double z) {
  if (!std::isfinite(w) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return std::nullopt;
  const double norm_sq = w * w + x * x + y * y + z * z;
  if (norm_sq < 1e-12) return std::nullopt;
  // The usual formula divided through by |q|^2, so a non-unit quaternion gives the yaw of its normalised self.
  return std::atan2(2.0 * (w * z + x * y), norm_sq - 2.0 * (y * y + z * z));
}

}  // namespace pushflow::filters
