#pragma once
// Numerical hygiene for filter covariances.

#include <Eigen/Core>

namespace pushflow::filters {

// Makes a covariance exactly symmetric (rounding drifts it) and reports whether it is still usable: finite, with a
// non-negative diagonal.
template <int N>
bool symmetrize_and_check(Eigen::Matrix<double, N, N>& covariance) {
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  if (!covariance.allFinite()) return false;
  return (covariance.diagonal().array() >= 0.0).all();
}

}  // namespace pushflow::filters
