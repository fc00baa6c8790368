#include "filters/body_velocity_ukf.h"

#include <pushflow/planar_pose.h>
#include "filters/covariance_checks.h"
#include "filters/planar_motion_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>

namespace pushflow::filters {
namespace {

constexpr int kDim = BodyVelocityUkf::kDim;
constexpr int kNumSigma = 2 * kDim + 1;
constexpr int kTheta = 2;
using SigmaMatrix = Eigen::Matrix<double, kDim, kNumSigma>;

// Weights of the scaled unscented transform for alpha = 1, beta = 2, kappa = 0 (lambda = 0).
constexpr double kSpread = kDim;  // n + lambda
constexpr double kMeanWeightCentre = 0.0;
constexpr double kCovWeightCentre = 2.0;  // lambda / (n + lambda) + 1 - alpha^2 + beta
constexpr double kWeightOther = 1.0 / (2.0 * kSpread);

double mean_weight(int i) { return i == 0 ? kMeanWeightCentre : kWeightOther; }
double cov_weight(int i) { return i == 0 ? kCovWeightCentre : kWeightOther; }

Eigen::Matrix2d rotation(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

// Columns: the mean, then mean +- the columns of the scaled Cholesky factor. False when P has no factor.
bool make_sigma_points(const BodyVelocityUkf::State& mean, const BodyVelocityUkf::Covariance& covariance,
                       SigmaMatrix* points) {
  Eigen::LLT<BodyVelocityUkf::Covariance> llt(kSpread * covariance);
  if (llt.info() != Eigen::Success) return false;
  const BodyVelocityUkf::Covariance root = llt.matrixL();
  points->col(0) = mean;
  for (int i = 0; i < kDim; ++i) {
    points->col(1 + i) = mean + root.col(i);
    points->col(1 + kDim + i) = mean - root.col(i);
  }
  return true;
}

// Weighted mean of points whose row `angle_row` is an angle (circular mean there).
template <int Rows>
Eigen::Matrix<double, Rows, 1> weighted_mean(const Eigen::Matrix<double, Rows, kNumSigma>& points, int angle_row) {
  Eigen::Matrix<double, Rows, 1> mean = Eigen::Matrix<double, Rows, 1>::Zero();
  double sin_sum = 0.0, cos_sum = 0.0;
  for (int i = 0; i < kNumSigma; ++i) {
    mean += mean_weight(i) * points.col(i);
    sin_sum += mean_weight(i) * std::sin(points(angle_row, i));
    cos_sum += mean_weight(i) * std::cos(points(angle_row, i));
  }
  mean(angle_row) = std::atan2(sin_sum, cos_sum);
  return mean;
}

}  // namespace

BodyVelocityUkf::BodyVelocityUkf(const NoiseModel& noise) : noise_(noise) {
  measurement_covariance_ = Vector3(noise.position_std_m * noise.position_std_m,
                                    noise.position_std_m * noise.position_std_m, noise.yaw_std_rad * noise.yaw_std_rad)
                                .asDiagonal();
}

void BodyVelocityUkf::initialize(const Vector3& measured_pose) {
  state_.head<3>() = measured_pose;
  state_(kTheta) = wrap_angle(measured_pose(kTheta));
  state_.tail<3>().setZero();
  covariance_.setZero();
  covariance_.topLeftCorner<3, 3>() = measurement_covariance_;
  const double v0 = noise_.initial_velocity_std_mps, w0 = noise_.initial_omega_std_radps;
  covariance_.bottomRightCorner<3, 3>() = Vector3(v0 * v0, v0 * v0, w0 * w0).asDiagonal();
}

BodyVelocityUkf::State BodyVelocityUkf::propagate(const State& s, double dt_s) {
  State next = s;  // the body-frame velocity is constant
  next.head<3>() = integrate_body_twist(s.head<3>(), s(3), s(4), s(5), dt_s);
  return next;
}

bool BodyVelocityUkf::predict(double dt_s) {
  SigmaMatrix points;
  if (!make_sigma_points(state_, covariance_, &points)) return false;
  for (int i = 0; i < kNumSigma; ++i) points.col(i) = propagate(points.col(i), dt_s);
  const State mean = weighted_mean<kDim>(points, kTheta);

  Covariance predicted = Covariance::Zero();
  for (int i = 0; i < kNumSigma; ++i) {
    State d = points.col(i) - mean;
    d(kTheta) = wrap_angle(d(kTheta));
    predicted += cov_weight(i) * d * d.transpose();
  }

  // Additive process noise: white acceleration in the body frame (isotropic, so its position part is the same in
  // any frame) and white angular acceleration; the position/velocity cross terms rotate with the heading.
  const double qa = noise_.accel_std_mps2 * noise_.accel_std_mps2;
  const double qw = noise_.angular_accel_std_radps2 * noise_.angular_accel_std_radps2;
  const double dt2 = dt_s * dt_s, dt3 = dt2 * dt_s;
  Covariance process_noise = Covariance::Zero();
  process_noise.block<2, 2>(0, 0) = qa * dt3 / 3.0 * Eigen::Matrix2d::Identity();
  process_noise.block<2, 2>(0, 3) = qa * dt2 / 2.0 * rotation(mean(kTheta));
  process_noise.block<2, 2>(3, 0) = process_noise.block<2, 2>(0, 3).transpose();
  process_noise.block<2, 2>(3, 3) = qa * dt_s * Eigen::Matrix2d::Identity();
  process_noise(2, 2) = qw * dt3 / 3.0;
  process_noise(2, 5) = process_noise(5, 2) = qw * dt2 / 2.0;
  process_noise(5, 5) = qw * dt_s;

  state_ = mean;
  covariance_ = predicted + process_noise;
  return symmetrize_and_check(covariance_);
}

bool BodyVelocityUkf::predict_measurement(const Vector3& measured_pose, MeasurementPrediction* out) const {
  SigmaMatrix points;
  if (!make_sigma_points(state_, covariance_, &points)) return false;
  const Eigen::Matrix<double, 3, kNumSigma> measurements = points.topRows<3>();  // h(s) = (x, y, theta)
  const Vector3 expected = weighted_mean<3>(measurements, kTheta);

  Matrix3 innovation_cov = measurement_covariance_;
  Eigen::Matrix<double, kDim, 3> cross = Eigen::Matrix<double, kDim, 3>::Zero();
  for (int i = 0; i < kNumSigma; ++i) {
    Vector3 dz = measurements.col(i) - expected;
    dz(kTheta) = wrap_angle(dz(kTheta));
    State dx = points.col(i) - state_;
    dx(kTheta) = wrap_angle(dx(kTheta));
    innovation_cov += cov_weight(i) * dz * dz.transpose();
    cross += cov_weight(i) * dx * dz.transpose();
  }
  out->innovation.residual = measured_pose - expected;
  out->innovation.residual(kTheta) = wrap_angle(out->innovation.residual(kTheta));
  out->innovation.covariance = innovation_cov;
  out->cross_covariance = cross;
  return true;
}

Innovation BodyVelocityUkf::innovation(const Vector3& measured_pose) const {
  MeasurementPrediction prediction;
  if (!predict_measurement(measured_pose, &prediction)) {
    // No usable covariance: an innovation no gate accepts.
    prediction.innovation.residual = measured_pose - state_.head<3>();
    prediction.innovation.covariance = Matrix3::Zero();
  }
  return prediction.innovation;
}

bool BodyVelocityUkf::update(const Vector3& measured_pose) {
  MeasurementPrediction prediction;
  if (!predict_measurement(measured_pose, &prediction)) return false;
  const Innovation& innov = prediction.innovation;
  Eigen::LLT<Matrix3> innovation_llt(innov.covariance);
  if (innovation_llt.info() != Eigen::Success) return false;

  // S is 3x3: its closed-form inverse is exact enough once the factorisation has shown it positive definite.
  const Eigen::Matrix<double, kDim, 3> gain = prediction.cross_covariance * innov.covariance.inverse();
  state_ += gain * innov.residual;
  state_(kTheta) = wrap_angle(state_(kTheta));
  covariance_ -= gain * innov.covariance * gain.transpose();
  return symmetrize_and_check(covariance_);
}

PlanarMotion BodyVelocityUkf::estimate() const {
  const double theta = state_(kTheta), u = state_(3), v = state_(4);
  const Eigen::Matrix2d r = rotation(theta);

  // World velocity = (R(theta) (u, v), omega); its covariance to first order through the Jacobian in the state.
  Eigen::Matrix<double, 3, kDim> jacobian = Eigen::Matrix<double, 3, kDim>::Zero();
  jacobian.block<2, 1>(0, kTheta) = Eigen::Vector2d(-std::sin(theta) * u - std::cos(theta) * v,
                                                     std::cos(theta) * u - std::sin(theta) * v);
  jacobian.block<2, 2>(0, 3) = r;
  jacobian(2, 5) = 1.0;

  PlanarMotion m;
  m.pose = state_.head<3>();
  m.velocity.head<2>() = r * Eigen::Vector2d(u, v);
  m.velocity(2) = state_(5);
  m.pose_covariance = covariance_.topLeftCorner<3, 3>();
  m.velocity_covariance = jacobian * covariance_ * jacobian.transpose();
  return m;
}

}  // namespace pushflow::filters
