#include "pnn/robot_kinematics.h"

namespace pushflow::pnn {

void step_unicycle(const ControlBatch& controls, float dt_s, StateBatch* states) {
  auto theta = states->row(kRobotTheta).array();
  const auto v = controls.row(0).array(), w = controls.row(1).array();
  const Eigen::ArrayXXf heading = theta + 0.5f * dt_s * w;
  states->row(kRobotX).array() += dt_s * v * heading.cos();
  states->row(kRobotY).array() += dt_s * v * heading.sin();
  theta += dt_s * w;
  states->row(kRobotV) = controls.row(0);
  states->row(kRobotW) = controls.row(1);
}

}  // namespace pushflow::pnn
