#include "pnn/evaluation.h"

#include "pnn/propagator.h"
#include "pnn/robot_kinematics.h"

#include <pushflow/planar_pose.h>

#include <algorithm>
#include <cmath>

namespace pushflow::pnn {

PredictionError open_loop_error(const Ensemble& model, const std::vector<Trajectory>& trajectories, int steps,
                                RobotInRollout robot) {
  // Every (trajectory, start) pair is one column, so the whole set is propagated as one batch.
  struct Start {
    const Trajectory* trajectory;
    int index;
  };
  std::vector<Start> starts;
  for (const Trajectory& t : trajectories) {
    for (int i = 0; i + steps < t.steps(); ++i) starts.push_back({&t, i});
  }
  PredictionError result;
  if (starts.empty() || steps < 1) return result;
  const int n = static_cast<int>(starts.size());
  StateBatch state(kStateDim, n);
  ControlBatch control(kControlDim, n);
  for (int c = 0; c < n; ++c) state.col(c) = starts[c].trajectory->states.col(starts[c].index);
  // Trajectories are runs of rows dt apart (read_step_logs), so any one step gives the control period.
  const Trajectory& first = *starts.front().trajectory;
  const float dt_s = static_cast<float>(first.t_s[1] - first.t_s[0]);
  ObjectPropagator propagator(&model, Propagation::kMean);
  ObjectBatch next;
  Eigen::VectorXf spread;
  for (int k = 0; k < steps; ++k) {
    for (int c = 0; c < n; ++c) control.col(c) = starts[c].trajectory->controls.col(starts[c].index + k);
    propagator.step(state, control, n, &next, &spread);
    if (robot == RobotInRollout::kUnicycle) step_unicycle(control, dt_s, &state);
    for (int c = 0; c < n; ++c) {
      if (robot == RobotInRollout::kLogged)
        state.col(c).head<5>() = starts[c].trajectory->states.col(starts[c].index + k + 1).head<5>();
      state.col(c).tail<kObjectDim>() = next.col(c);
    }
  }
  std::vector<double> position_errors(static_cast<size_t>(n));
  double yaw_sum = 0, still_sum = 0;
  for (int c = 0; c < n; ++c) {
    const auto truth = starts[c].trajectory->states.col(starts[c].index + steps);
    const auto start = starts[c].trajectory->states.col(starts[c].index);
    position_errors[static_cast<size_t>(c)] =
        std::hypot(state(kObjectX, c) - truth(kObjectX), state(kObjectY, c) - truth(kObjectY));
    yaw_sum += std::abs(wrap_angle(state(kObjectTheta, c) - truth(kObjectTheta)));
    still_sum += std::hypot(start(kObjectX) - truth(kObjectX), start(kObjectY) - truth(kObjectY));
  }
  result.count = n;
  double sum = 0;
  for (double e : position_errors) sum += e;
  result.mean_position_m = sum / n;
  std::nth_element(position_errors.begin(), position_errors.begin() + n / 2, position_errors.end());
  result.median_position_m = position_errors[static_cast<size_t>(n / 2)];
  result.mean_yaw_rad = yaw_sum / n;
  result.still_mean_position_m = still_sum / n;
  return result;
}

}  // namespace pushflow::pnn
