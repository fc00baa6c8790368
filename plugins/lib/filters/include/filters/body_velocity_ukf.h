#pragma once
// Unscented Kalman filter with a constant-velocity model in the body frame: the body keeps its forward and lateral
// speed (u, v) and its turn rate omega, so its world velocity turns with it (a constant-turn model that also allows
// side slip). This suits a pushed box, whose velocity is tied to its own axes more than to the world's.
//
// State s = (x, y, theta, u, v, omega): pose in W, velocity in the body frame. Motion over dt, exactly integrated:
//   theta' = theta + omega dt
//   (x, y)' = (x, y) + R(theta) * integral_0^dt R(omega t) dt * (u, v)
// Measurement: z = (x, y, theta). Reported velocities are rotated into W.
//
// Sigma points: the scaled unscented transform with alpha = 1, beta = 2, kappa = 0 (2n + 1 = 13 points, spread
// sqrt(n) standard deviations, all mean weights non-negative so the circular mean of theta is well defined).

#include "filters/planar_pose_filter.h"

#include <Eigen/Core>

namespace pushflow::filters {

class BodyVelocityUkf final : public PlanarPoseFilter {
 public:
  static constexpr int kDim = 6;
  using State = Eigen::Matrix<double, kDim, 1>;
  using Covariance = Eigen::Matrix<double, kDim, kDim>;

  explicit BodyVelocityUkf(const NoiseModel& noise);

  void initialize(const Vector3& measured_pose) override;
  bool predict(double dt_s) override;
  Innovation innovation(const Vector3& measured_pose) const override;
  bool update(const Vector3& measured_pose) override;
  PlanarMotion estimate() const override;
  std::string name() const override { return "ukf"; }

  const State& state() const { return state_; }
  const Covariance& covariance() const { return covariance_; }

  // The motion model on one state (exposed for tests).
  static State propagate(const State& s, double dt_s);

 private:
  struct MeasurementPrediction {
    Innovation innovation;
    Eigen::Matrix<double, kDim, 3> cross_covariance;  // between state and measurement
  };
  // The unscented measurement step; false when the covariance has no Cholesky factor.
  bool predict_measurement(const Vector3& measured_pose, MeasurementPrediction* out) const;

  NoiseModel noise_;
  Matrix3 measurement_covariance_;
  State state_ = State::Zero();
  Covariance covariance_ = Covariance::Identity();
};

}  // namespace pushflow::filters
