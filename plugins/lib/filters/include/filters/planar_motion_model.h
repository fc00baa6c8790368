#pragma once
// Rigid-body motion in the plane at a constant body-frame twist, integrated exactly. Shared by the unscented filter's
// motion model and by anything that moves a planar pose forward in time (e.g. a unicycle robot, lateral speed 0).

#include <Eigen/Core>

namespace pushflow::filters {

// The pose (x m, y m, theta rad) reached after dt_s at forward speed u_mps, lateral speed v_mps (both along the
// body's own axes) and turn rate omega_radps. theta of the result is wrapped to [-pi, pi).
Eigen::Vector3d integrate_body_twist(const Eigen::Vector3d& pose, double u_mps, double v_mps, double omega_radps,
                                     double dt_s);

}  // namespace pushflow::filters
