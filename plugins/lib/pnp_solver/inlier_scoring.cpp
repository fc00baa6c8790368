#include "inlier_scoring.h"

#include <algorithm>

namespace pushflow::pnp_solver {
namespace {

// Points per early-termination check: large enough to keep the vector loop busy, small enough to stop soon.
constexpr int kBlock = 256;

inline bool is_inlier(const ScoringPoints& p, const float* m, float threshold_sq, int i) {
  const float X = m[0] * p.x[i] + m[1] * p.y[i] + m[2] * p.z[i] + m[3];
  const float Y = m[4] * p.x[i] + m[5] * p.y[i] + m[6] * p.z[i] + m[7];
  const float Z = m[8] * p.x[i] + m[9] * p.y[i] + m[10] * p.z[i] + m[11];
  const float du = X - p.u_centered[i] * Z;
  const float dv = Y - p.v_centered[i] * Z;
  return (du * du + dv * dv < threshold_sq * Z * Z) & (Z > 0.0f);
}

}  // namespace

ScoringPose make_scoring_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double fx, double fy) {
  ScoringPose s;
  const double row_scale[3] = {fx, fy, 1.0};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) s.m[4 * r + c] = static_cast<float>(row_scale[r] * R(r, c));
    s.m[4 * r + 3] = static_cast<float>(row_scale[r] * t(r));
  }
  return s;
}

int count_inliers(const ScoringPoints& points, const ScoringPose& pose, float threshold_sq, int to_beat) {
  const float* m = pose.m;
  int count = 0;
  for (int begin = 0; begin < points.n; begin += kBlock) {
    const int end = std::min(points.n, begin + kBlock);
    int block_count = 0;
    for (int i = begin; i < end; ++i) block_count += is_inlier(points, m, threshold_sq, i);
    count += block_count;
    if (count + (points.n - end) <= to_beat) return count;
  }
  return count;
}

void collect_inliers(const ScoringPoints& points, const ScoringPose& pose, float threshold_sq,
                     std::vector<int>* inliers) {
  // Branch-free compaction: every index is written, and the write position advances only for inliers (about a
  // third of the tests would be mispredicted branches otherwise).
  inliers->resize(points.n);
  int* out = inliers->data();
  int count = 0;
  for (int i = 0; i < points.n; ++i) {
    out[count] = i;
    count += is_inlier(points, pose.m, threshold_sq, i);
  }
  inliers->resize(count);
}

}  // namespace pushflow::pnp_solver
