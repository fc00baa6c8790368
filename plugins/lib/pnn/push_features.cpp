#include "pnn/push_features.h"

#include <pushflow/planar_pose.h>

#include <cmath>

namespace pushflow::pnn {

void encode_features(const StateBatch& states, const ControlBatch& controls, Eigen::MatrixXf* features) {
  const Eigen::Index n = states.cols();
  features->resize(kFeatureDim, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto s = states.col(i);
    const float c = std::cos(s(kRobotTheta)), sn = std::sin(s(kRobotTheta));
    const float dx = s(kObjectX) - s(kRobotX), dy = s(kObjectY) - s(kRobotY);
    const float rel_yaw = s(kObjectTheta) - s(kRobotTheta);
    auto f = features->col(i);
    f(0) = c * dx + sn * dy;
    f(1) = -sn * dx + c * dy;
    f(2) = std::sin(rel_yaw);
    f(3) = std::cos(rel_yaw);
    f(4) = c * s(kObjectVx) + sn * s(kObjectVy);
    f(5) = -sn * s(kObjectVx) + c * s(kObjectVy);
    f(6) = s(kObjectOmega);
    f(7) = s(kRobotV);
    f(8) = s(kRobotW);
    f(9) = controls(0, i);
    f(10) = controls(1, i);
  }
}

void encode_targets(const StateBatch& states, const StateBatch& next_states, Eigen::MatrixXf* targets) {
  const Eigen::Index n = states.cols();
  targets->resize(kTargetDim, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto s = states.col(i);
    const auto s1 = next_states.col(i);
    const float c = std::cos(s(kRobotTheta)), sn = std::sin(s(kRobotTheta));
    const float dx = s1(kObjectX) - s(kObjectX), dy = s1(kObjectY) - s(kObjectY);
    const float dvx = s1(kObjectVx) - s(kObjectVx), dvy = s1(kObjectVy) - s(kObjectVy);
    auto t = targets->col(i);
    t(0) = c * dx + sn * dy;
    t(1) = -sn * dx + c * dy;
    t(2) = wrap_angle(s1(kObjectTheta) - s(kObjectTheta));
    t(3) = c * dvx + sn * dvy;
    t(4) = -sn * dvx + c * dvy;
    t(5) = s1(kObjectOmega) - s(kObjectOmega);
  }
}

void apply_targets(const StateBatch& states, const Eigen::MatrixXf& targets, ObjectBatch* next_objects) {
  const Eigen::Index n = states.cols();
  next_objects->resize(kObjectDim, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto s = states.col(i);
    const auto t = targets.col(i);
    const float c = std::cos(s(kRobotTheta)), sn = std::sin(s(kRobotTheta));
    auto o = next_objects->col(i);
    o(kX) = s(kObjectX) + c * t(0) - sn * t(1);
    o(kY) = s(kObjectY) + sn * t(0) + c * t(1);
    o(kTheta) = wrap_angle(s(kObjectTheta) + t(2));
    o(kVx) = s(kObjectVx) + c * t(3) - sn * t(4);
    o(kVy) = s(kObjectVy) + sn * t(3) + c * t(4);
    o(kOmega) = s(kObjectOmega) + t(5);
  }
}

}  // namespace pushflow::pnn
