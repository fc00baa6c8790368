#pragma once
// The RANSAC inner loop: counting the correspondences a hypothesis explains. Single precision, structure of arrays
// and no division, so the compiler vectorizes it (8 points per AVX2 instruction).
//
// A point p is an inlier of (R, t) when it is in front of the camera and its reprojection error is below the
// threshold. With P = R p + t, rows 0 and 1 of (R, t) pre-multiplied by fx and fy, and (u', v') the pixel relative
// to the principal point:  (P_x - u' P_z)^2 + (P_y - v' P_z)^2 < threshold^2 P_z^2,  i.e. the error times P_z.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pushflow::pnp_solver {

struct ScoringPoints {
  const float* x;
  const float* y;
  const float* z;
  const float* u_centered;  // u - cx
  const float* v_centered;  // v - cy
  int n;
};

// A hypothesis in the form the scoring loop wants (see above).
struct ScoringPose {
  float m[12];  // row-major 3x4 [fx r0 | fx t0; fy r1 | fy t1; r2 | t2]
};
ScoringPose make_scoring_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double fx, double fy);

// The number of inliers, or any number <= to_beat once it is certain the count cannot exceed to_beat (the scan
// stops early then).
int count_inliers(const ScoringPoints& points, const ScoringPose& pose, float threshold_sq, int to_beat);

// The indices of all inliers, ascending.
void collect_inliers(const ScoringPoints& points, const ScoringPose& pose, float threshold_sq,
                     std::vector<int>* inliers);

}  // namespace pushflow::pnp_solver
