#pragma once
// The pushing problem as MPPI sees it: scores sampled control sequences by rolling the robot forward with unicycle
// kinematics and the box with the learned ensemble, all samples in one batch per step.
//
// Costs of one rollout (summed over the horizon, then averaged over a sample's particles):
//   goal          * |p_box - goal|                     every step, metres
//   terminal_goal * |p_box(H) - goal|                  at the end
//   control       * (v^2 + w^2)                        every step
//   contact       * ((x_R - x_c)^2 + max(0, |y_R - y_c| - lateral_tolerance)^2)
//                 where (x_R, y_R) is the box centre in the robot frame and (x_c, y_c) the contact offset: keeps
//                 the robot behind the box, where the bumper touches it
//   separation    * max(0, gap)^2                      every step, where gap is the distance between the bumper
//                 and the box footprint (mppi/contact.h, task.geometry): the bumper leaving the box. The contact
//                 term alone charges a box that sits off-centre on the bumper more than a gap in front of it, so
//                 without this term the cheapest way to centre the box is often to turn away from it
//   alignment     * (1 - cos a) * min(1, |p_box - goal| / alignment_fade_m)    every step, where a is the angle between
//                 the push line (robot to box) and the line from the box to the goal: pushes aim at the goal before
//                 the box drifts where it can no longer be steered; it fades out near the goal
//   disagreement  * ensemble position variance (m^2)  every step: avoids pushes the model does not know

#include <mppi/contact.h>
#include <mppi/mppi.h>
#include <pnn/ensemble.h>
#include <pnn/propagator.h>
#include <pnn/robot_kinematics.h>

#include <Eigen/Core>

namespace pushflow::mppi {

struct PushCostWeights {
  float goal = 1.0f;
  float terminal_goal = 10.0f;
  float control = 0.1f;
  float contact = 20.0f;
  float separation = 0.0f;
  float alignment = 3.0f;
  float disagreement = 50.0f;
};

// When the controller ends the push (its final control action, after which it holds the robot still): the box is
// within goal_tolerance_m of the goal, or it is within give_up_radius_m and the optimized plan brings it less than
// min_progress_m closer than it is now (the box is passing the goal, and pushing on would only move it away).
struct PushStopRule {
  float goal_tolerance_m = 0.1f;
  float give_up_radius_m = 0.5f;
  float min_progress_m = 0.02f;
};

struct PushTask {
  float dt_s = 0.1f;                            // one model step
  Eigen::Vector2f goal_xy_m{5.0f, 0.0f};
  PushStopRule stop;
  Eigen::Vector2f contact_offset_m{0.5f, 0.0f};  // box centre in the robot frame when pushing
  float lateral_tolerance_m = 0.1f;
  ContactGeometry geometry;                     // bumper and box footprint, for the separation cost
  float alignment_fade_m = 0.5f;
  PushCostWeights weights;
};

using PushState = Eigen::Matrix<float, pnn::kStateDim, 1>;

// The contact offset to keep, from a state where the robot touches the box (the start of a trial): the box centre's
// distance ahead of the robot, and zero sideways, so that pushes aim through the box centre and a box that starts
// off-centre on the bumper is brought back to the middle instead of being kept at the edge.
Eigen::Vector2f contact_offset_from_state(const PushState& state);

// Whether the push is over by task.stop, from the current state and the plan's mean rollout (11 x (H + 1), column 0
// the current state, as rollout_mean() gives it).
bool push_finished(const PushTask& task, const pnn::StateBatch& planned_states);

class PushRolloutEvaluator : public RolloutEvaluator {
 public:
  // `model` must outlive the evaluator.
  PushRolloutEvaluator(const pnn::Ensemble* model, pnn::Propagation mode, uint64_t seed);

  void set_task(const PushTask& task) { task_ = task; }
  const PushTask& task() const { return task_; }
  void set_state(const PushState& state) { state_ = state; }

  void evaluate(const std::vector<Eigen::Matrix2Xf>& controls, Eigen::VectorXf* costs) override;

  // The plan (2 x H) rolled out with the ensemble mean. Output: states (11 x (H + 1)), column 0 the current state.
  void rollout_mean(const Eigen::Matrix2Xf& plan, pnn::StateBatch* states);

 private:
  const pnn::Ensemble* model_;
  pnn::ObjectPropagator propagator_;
  pnn::ObjectPropagator mean_propagator_;
  PushTask task_;
  PushState state_ = PushState::Zero();
  // Scratch.
  pnn::StateBatch particles_, next_particles_;
  pnn::ControlBatch particle_controls_;
  pnn::ObjectBatch next_objects_;
  Eigen::VectorXf spread_, particle_costs_;
};

}  // namespace pushflow::mppi
