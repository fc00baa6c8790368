#pragma once
// Prediction error of a model on logged trajectories, as the trainer reports it and the tests bound it.
//
// Open-loop error over `steps` steps: from every start index of every trajectory, the object is propagated with the
// ensemble mean for `steps` steps under the logged commands, and the predicted object pose is compared with the
// logged one. steps = 1 is the one-step error. The robot either replays its logged states (the model alone is
// judged) or is rolled out with unicycle kinematics from the start state, as the controller's rollouts do.

#include "pnn/ensemble.h"
#include "pnn/step_log.h"

#include <vector>

namespace pushflow::pnn {

struct PredictionError {
  long long count = 0;           // predictions compared
  double mean_position_m = 0;    // mean planar position error
  double median_position_m = 0;
  double mean_yaw_rad = 0;       // mean absolute yaw error
  // The same for the "box stays where it is" baseline, to show what the model adds.
  double still_mean_position_m = 0;
};

enum class RobotInRollout { kLogged, kUnicycle };

PredictionError open_loop_error(const Ensemble& model, const std::vector<Trajectory>& trajectories, int steps,
                                RobotInRollout robot = RobotInRollout::kLogged);

}  // namespace pushflow::pnn
