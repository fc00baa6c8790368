#include "filters/planar_motion_model.h"

#include <pushflow/planar_pose.h>

#include <cmath>

namespace pushflow::filters {

Eigen::Vector3d integrate_body_twist(const Eigen::Vector3d& pose, double u_mps, double v_mps, double omega_radps,
                                     double dt_s) {
  const double turn = omega_radps * dt_s;
  // integral_0^dt R(omega t) dt = [[a, -b], [b, a]] with a = sin(turn)/omega, b = (1 - cos(turn))/omega; a Taylor
  // series near zero turn, where the closed form divides ~0 by ~0.
  double a, b;
  if (std::abs(turn) < 1e-4) {
    a = dt_s * (1.0 - turn * turn / 6.0);
    b = dt_s * (turn / 2.0 - turn * turn * turn / 24.0);
  } else {
    a = std::sin(turn) / omega_radps;
    b = (1.0 - std::cos(turn)) / omega_radps;
  }
  const double dx_body = a * u_mps - b * v_mps, dy_body = b * u_mps + a * v_mps;
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  return Eigen::Vector3d(pose(0) + c * dx_body - s * dy_body, pose(1) + s * dx_body + c * dy_body,
                         wrap_angle(pose(2) + turn));
}

}  // namespace pushflow::filters
