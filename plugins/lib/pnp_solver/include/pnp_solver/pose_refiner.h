#pragma once
// Levenberg-Marquardt refinement of a camera pose on the reprojection error, with analytic Jacobians.
//
// The pose is updated on SE(3) by a left increment: R <- Exp(w) R, t <- Exp(w) t + v for delta = (w, v), so the
// derivative of a camera-frame point P with respect to delta is [-[P]x | I], and the residual Jacobian follows from
// the pinhole projection. The 6x6 normal equations are accumulated in one pass over the points.

#include "pnp_solver/correspondence_set.h"

#include <Eigen/Core>

namespace pushflow::pnp_solver {

struct RefineStats {
  int iterations = 0;     // accepted and rejected LM steps taken
  double rms_px = 0.0;    // reprojection RMS (per point, pixels) at the returned pose
  bool converged = false; // the last step changed the cost by a negligible amount
};

// Inputs:
//   camera: intrinsics. u, v, x, y, z: n correspondences (pixels, metres), structure of arrays.
//   max_iterations: LM steps at most.
// In/out:
//   R_C_O, t_C_O: the starting pose, replaced by the refined one (never by a worse one).
// Points behind the camera at the starting pose make the cost infinite; the pose is then returned unchanged with
// rms_px = +inf.
RefineStats refine_pose_lm(const PinholeCamera& camera, const double* u, const double* v, const double* x,
                           const double* y, const double* z, int n, int max_iterations, Eigen::Matrix3d* R_C_O,
                           Eigen::Vector3d* t_C_O);

}  // namespace pushflow::pnp_solver
