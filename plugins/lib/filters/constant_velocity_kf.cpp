#include "filters/constant_velocity_kf.h"

#include <pushflow/planar_pose.h>
#include "filters/covariance_checks.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace pushflow::filters {

ConstantVelocityKf::ConstantVelocityKf(const NoiseModel& noise) : noise_(noise) {
  measurement_covariance_ = Vector3(noise.position_std_m * noise.position_std_m,
                                    noise.position_std_m * noise.position_std_m, noise.yaw_std_rad * noise.yaw_std_rad)
                                .asDiagonal();
}

void ConstantVelocityKf::initialize(const Vector3& measured_pose) {
  state_.head<3>() = measured_pose;
  state_(2) = wrap_angle(measured_pose(2));
  state_.tail<3>().setZero();
  covariance_.setZero();
  covariance_.topLeftCorner<3, 3>() = measurement_covariance_;
  const double v0 = noise_.initial_velocity_std_mps, w0 = noise_.initial_omega_std_radps;
  covariance_.bottomRightCorner<3, 3>() = Vector3(v0 * v0, v0 * v0, w0 * w0).asDiagonal();
}

bool ConstantVelocityKf::predict(double dt_s) {
  Covariance transition = Covariance::Identity();
  transition.topRightCorner<3, 3>() = dt_s * Matrix3::Identity();

  // Continuous white-noise acceleration of intensity q, integrated over dt, per axis:
  //   [q dt^3/3  q dt^2/2; q dt^2/2  q dt].
  const double qa = noise_.accel_std_mps2 * noise_.accel_std_mps2;
  const double qw = noise_.angular_accel_std_radps2 * noise_.angular_accel_std_radps2;
  const Vector3 intensity(qa, qa, qw);
  Covariance process_noise = Covariance::Zero();
  process_noise.topLeftCorner<3, 3>() = (intensity * dt_s * dt_s * dt_s / 3.0).asDiagonal();
  process_noise.topRightCorner<3, 3>() = (intensity * dt_s * dt_s / 2.0).asDiagonal();
  process_noise.bottomLeftCorner<3, 3>() = (intensity * dt_s * dt_s / 2.0).asDiagonal();
  process_noise.bottomRightCorner<3, 3>() = (intensity * dt_s).asDiagonal();

  state_ = transition * state_;
  state_(2) = wrap_angle(state_(2));
  covariance_ = transition * covariance_ * transition.transpose() + process_noise;
  return symmetrize_and_check(covariance_);
}

Innovation ConstantVelocityKf::innovation(const Vector3& measured_pose) const {
  Innovation result;
  result.residual = measured_pose - state_.head<3>();
  result.residual(2) = wrap_angle(result.residual(2));
  result.covariance = covariance_.topLeftCorner<3, 3>() + measurement_covariance_;
  return result;
}

bool ConstantVelocityKf::update(const Vector3& measured_pose) {
  const Innovation innov = innovation(measured_pose);
  Eigen::LLT<Matrix3> innovation_llt(innov.covariance);
  if (innovation_llt.info() != Eigen::Success) return false;

  // H = [I 0], so P H' is the first three columns of P.
  const Eigen::Matrix<double, 6, 3> cross = covariance_.leftCols<3>();
  // S is 3x3: its closed-form inverse is exact enough once the factorisation has shown it positive definite.
  const Eigen::Matrix<double, 6, 3> gain = cross * innov.covariance.inverse();
  state_ += gain * innov.residual;
  state_(2) = wrap_angle(state_(2));

  // Joseph form: stays symmetric positive semi-definite under rounding, unlike P - K H P.
  Covariance i_minus_kh = Covariance::Identity();
  i_minus_kh.leftCols<3>() -= gain;
  covariance_ = i_minus_kh * covariance_ * i_minus_kh.transpose() + gain * measurement_covariance_ * gain.transpose();
  return symmetrize_and_check(covariance_);
}

PlanarMotion ConstantVelocityKf::estimate() const {
  PlanarMotion m;
  m.pose = state_.head<3>();
  m.velocity = state_.tail<3>();
  m.pose_covariance = covariance_.topLeftCorner<3, 3>();
  m.velocity_covariance = covariance_.bottomRightCorner<3, 3>();
  return m;
}

}  // namespace pushflow::filters
