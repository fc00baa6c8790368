#pragma once
// The interface of a filter that tracks a rigid body moving in the plane from timestamped pose measurements.
//
// State estimate (always reported in the world frame W, whatever the filter keeps inside):
//   pose     = (x m, y m, theta rad), theta wrapped to [-pi, pi)
//   velocity = (vx m/s, vy m/s, omega rad/s)
// Measurement: the planar pose (x, y, theta) in W.
//
// Usage: initialize() on the first measurement, then for each later measurement predict(dt_s) to its time,
// optionally look at innovation() to gate it, and update() with it. A filter knows nothing of timestamps, outliers
// or warm-up: that policy lives with its user.

#include <Eigen/Core>

#include <memory>
#include <string>

namespace pushflow::filters {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

// Noise and prior of the motion and measurement models; all standard deviations.
struct NoiseModel {
  // White-noise acceleration: over dt_s, a velocity's std grows by accel_std * sqrt(dt_s).
  double accel_std_mps2 = 0.3;
  double angular_accel_std_radps2 = 0.6;
  // Measurement noise of the pose.
  double position_std_m = 0.01;
  double yaw_std_rad = 0.03;
  // Prior on the velocities at initialisation (their mean is zero).
  double initial_velocity_std_mps = 0.5;
  double initial_omega_std_radps = 1.0;
};

struct PlanarMotion {
  Vector3 pose = Vector3::Zero();      // x, y, theta
  Vector3 velocity = Vector3::Zero();  // vx, vy, omega (W)
  Matrix3 pose_covariance = Matrix3::Identity();
  Matrix3 velocity_covariance = Matrix3::Identity();
};

// The innovation of a measurement against the current state: residual (theta wrapped) and its covariance S.
struct Innovation {
  Vector3 residual = Vector3::Zero();
  Matrix3 covariance = Matrix3::Identity();
  // Squared Mahalanobis distance residual' S^-1 residual; chi-square with 3 degrees of freedom for a consistent
  // filter. Infinity when S is not positive definite.
  double normalized_squared() const;
};

class PlanarPoseFilter {
 public:
  virtual ~PlanarPoseFilter() = default;

  // Starts the track at a measured pose, velocities zero with the prior's spread.
  virtual void initialize(const Vector3& measured_pose) = 0;
  // Moves the estimate dt_s (>= 0) ahead. Returns false when the covariance has become numerically unusable; the
  // filter must then be initialised again.
  virtual bool predict(double dt_s) = 0;
  virtual Innovation innovation(const Vector3& measured_pose) const = 0;
  // Fuses a measurement at the current time. Returns false on numerical failure (re-initialise).
  virtual bool update(const Vector3& measured_pose) = 0;

  virtual PlanarMotion estimate() const = 0;
  virtual std::string name() const = 0;
};

enum class FilterKind {
  kConstantVelocityKf,  // linear Kalman filter, constant velocity in W
  kBodyVelocityUkf,     // unscented Kalman filter, constant velocity in the body frame (turns with the body)
};

std::unique_ptr<PlanarPoseFilter> make_filter(FilterKind kind, const NoiseModel& noise);

}  // namespace pushflow::filters
