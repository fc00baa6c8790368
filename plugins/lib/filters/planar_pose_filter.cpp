#include "filters/planar_pose_filter.h"

#include "filters/body_velocity_ukf.h"
#include "filters/constant_velocity_kf.h"

#include <Eigen/Cholesky>

#include <limits>

namespace pushflow::filters {

double Innovation::normalized_squared() const {
  Eigen::LLT<Matrix3> llt(covariance);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return residual.dot(llt.solve(residual));
}

std::unique_ptr<PlanarPoseFilter> make_filter(FilterKind kind, const NoiseModel& noise) {
  switch (kind) {
    case FilterKind::kConstantVelocityKf:
      return std::make_unique<ConstantVelocityKf>(noise);
    case FilterKind::kBodyVelocityUkf:
      return std::make_unique<BodyVelocityUkf>(noise);
  }
  return nullptr;
}

}  // namespace pushflow::filters
