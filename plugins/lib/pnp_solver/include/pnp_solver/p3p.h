#pragma once
// Minimal pose solver: three bearing vectors and three object points give up to four camera poses (P3P).
//
// The method follows the structure of Lambda Twist (Persson and Nordberg, ECCV 2018): the three law-of-cosines
// equations in the unknown depths lambda_i are two homogeneous quadrics whose pencil contains a degenerate member
// (one root of a cubic); that member factors into two planes through the origin, and each plane meets the quadrics
// in at most two rays. The depths are then polished by a few Gauss-Newton steps and the pose is aligned in closed
// form. No quartic has to be solved, which keeps it at about a microsecond per call.

#include <Eigen/Core>

#include <array>

namespace pushflow::pnp_solver {

struct P3pPose {
  Eigen::Matrix3d R_C_O;  // rotation object -> camera
  Eigen::Vector3d t_C_O;  // object origin in the camera frame, metres
};

// Inputs:
//   bearings[i]: unit vectors from the camera centre towards the three observations (camera frame).
//   points[i]:   the matching object-frame points, metres. They must span a proper triangle.
// Outputs:
//   poses[0 .. return value): every pose with positive depths for all three points.
// Returns the number of solutions (0..4); 0 for degenerate input (collinear points, parallel bearings).
int solve_p3p(const std::array<Eigen::Vector3d, 3>& bearings, const std::array<Eigen::Vector3d, 3>& points,
              std::array<P3pPose, 4>* poses);

}  // namespace pushflow::pnp_solver
