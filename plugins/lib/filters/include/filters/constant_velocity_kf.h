#pragma once
// Linear Kalman filter with a constant-velocity model on (x, y, theta), the estimator the thesis ran.
//
// State s = (x, y, theta, vx, vy, omega), velocities in W. Motion: pose += velocity * dt, velocity random-walks
// under continuous white-noise acceleration, independently per axis. Measurement: z = (x, y, theta) = H s.
// The model is linear, so this is the exact Bayesian filter for it; theta is the only non-linearity and is handled
// by wrapping the state and the innovation.

#include "filters/planar_pose_filter.h"

#include <Eigen/Core>

namespace pushflow::filters {

class ConstantVelocityKf final : public PlanarPoseFilter {
 public:
  using State = Eigen::Matrix<double, 6, 1>;
  using Covariance = Eigen::Matrix<double, 6, 6>;

  explicit ConstantVelocityKf(const NoiseModel& noise);

  void initialize(const Vector3& measured_pose) override;
  bool predict(double dt_s) override;
  Innovation innovation(const Vector3& measured_pose) const override;
  bool update(const Vector3& measured_pose) override;
  PlanarMotion estimate() const override;
  std::string name() const override { return "kf"; }

  const State& state() const { return state_; }
  const Covariance& covariance() const { return covariance_; }

 private:
  NoiseModel noise_;
  Matrix3 measurement_covariance_;
  State state_ = State::Zero();
  Covariance covariance_ = Covariance::Identity();
};

}  // namespace pushflow::filters
