#include "configuration_check.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

namespace pushflow::pnp_solver {

bool all_finite(const CorrespondenceSet& points, std::string* reason) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::isfinite(points.u_px[i]) && std::isfinite(points.v_px[i]) && std::isfinite(points.x_m[i]) &&
        std::isfinite(points.y_m[i]) && std::isfinite(points.z_m[i])) {
      continue;
    }
    std::ostringstream os;
    os << "correspondence " << i << " has a non-finite coordinate (u=" << points.u_px[i] << " v=" << points.v_px[i]
       << " x=" << points.x_m[i] << " y=" << points.y_m[i] << " z=" << points.z_m[i] << ")";
    *reason = os.str();
    return false;
  }
  return true;
}

bool is_well_conditioned(const CorrespondenceSet& points, std::string* reason) {
  const std::size_t n = points.size();
  if (n == 0) {
    *reason = "no correspondences";
    return false;
  }
  Eigen::Vector3d mean3 = Eigen::Vector3d::Zero();
  Eigen::Vector2d mean2 = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean3 += Eigen::Vector3d(points.x_m[i], points.y_m[i], points.z_m[i]);
    mean2 += Eigen::Vector2d(points.u_px[i], points.v_px[i]);
  }
  mean3 /= static_cast<double>(n);
  mean2 /= static_cast<double>(n);
  Eigen::Matrix3d cov3 = Eigen::Matrix3d::Zero();
  Eigen::Matrix2d cov2 = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d3 = Eigen::Vector3d(points.x_m[i], points.y_m[i], points.z_m[i]) - mean3;
    const Eigen::Vector2d d2 = Eigen::Vector2d(points.u_px[i], points.v_px[i]) - mean2;
    cov3.noalias() += d3 * d3.transpose();
    cov2.noalias() += d2 * d2.transpose();
  }
  cov3 /= static_cast<double>(n);
  cov2 /= static_cast<double>(n);

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig3;
  eig3.computeDirect(cov3, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d s3 = eig3.eigenvalues();  // ascending variances, m^2
  // Variance ratios: 1e-10 is a spread ratio of 1e-5, far below any real object, far above rounding.
  if (!(s3(2) > 1e-12)) {
    *reason = "all object points coincide (spread below 1 micrometre)";
    return false;
  }
  if (!(s3(1) > 1e-10 * s3(2))) {
    *reason = "the object points are collinear";
    return false;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig2;
  eig2.computeDirect(cov2, Eigen::EigenvaluesOnly);
  const Eigen::Vector2d s2 = eig2.eigenvalues();  // px^2
  if (!(s2(1) > 1e-6)) {
    *reason = "all image points coincide";
    return false;
  }
  if (!(s2(0) > 1e-10 * s2(1))) {
    *reason = "the image points are collinear (the camera centre lies in the plane of the object points)";
    return false;
  }
  return true;
}

}  // namespace pushflow::pnp_solver
