#pragma once
// Command policies for collecting pushing data. The data must cover what the controller will ask of the model:
// mostly pushes that keep the box on the bumper, steered in many directions and at many speeds, some that lose it,
// and pushes that head for a goal the way a controller does.

#include <pushflow/planar_pose.h>

#include <Eigen/Core>

#include <random>

namespace pushflow::train_pnn {

enum class PolicyKind {
  kExploratory,   // smoothly varying random commands, steered back towards the box so contact mostly holds
  kGoalDirected,  // steers the box towards a goal, with a little command noise
};

class PushPolicy {
 public:
  PushPolicy(PolicyKind kind, const Eigen::Vector2d& goal_xy_m, uint64_t seed);
  // The command [v m/s, w rad/s] for the current robot and box poses (W).
  Eigen::Vector2d command(const PlanarPose& robot, const PlanarPose& box, double dt_s);

 private:
  PolicyKind kind_;
  Eigen::Vector2d goal_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  // Ornstein-Uhlenbeck state of the exploratory commands.
  double v_noise_ = 0, w_noise_ = 0;
  double v_mean_;        // cruise speed of this episode
  double centring_gain_;  // how strongly this episode steers back towards the box
};

}  // namespace pushflow::train_pnn
