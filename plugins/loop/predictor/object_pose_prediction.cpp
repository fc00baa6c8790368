#include "object_pose_prediction.h"

#include <pushflow/planar_pose.h>

#include <cmath>

namespace pushflow::predictor {

Eigen::Matrix<float, pnn::kObjectDim, 1> predict_object(const pnn::Ensemble& model,
                                                        const Eigen::Matrix<float, pnn::kStateDim, 1>& state,
                                                        const Eigen::Vector2f& command) {
  pnn::ObjectPropagator propagator(&model, pnn::Propagation::kMean);
  const pnn::StateBatch states = state;
  const pnn::ControlBatch controls = command;
  pnn::ObjectBatch next;
  Eigen::VectorXf spread;
  propagator.step(states, controls, 1, &next, &spread);
  return next.col(0);
}

Eigen::Isometry3d lift_to_pose(double x_m, double y_m, double yaw_rad, const Eigen::Isometry3d& T_W_O_estimate) {
  const Eigen::Matrix3d R = T_W_O_estimate.linear();
  // Yaw of the object's x axis, as in the planar state; what is left after removing it is the tilt.
  const double estimate_yaw = yaw_of(R);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-estimate_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  T.translation() << x_m, y_m, T_W_O_estimate.translation().z();
  return T;
}

}  // namespace pushflow::predictor
