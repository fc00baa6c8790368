#pragma once
// mppi: the pushing controller. Each `state` runs one MPPI iteration over sampled command sequences, rolling the
// robot with unicycle kinematics and the box with the learned ensemble, and sends the plan's first command.
//
//   state (PushState)          --+
//   goal_pose (Pose, optional) --+--> mppi --> cmd_vel (Control: u_opt, stamped with the state's time)
//                                         --> rollout (PlannedRollout: the optimized plan and its predicted states)
//
// A state that is not ready, not finite or implausible is refused: the robot is told to stop (v = w = 0) and the plan
// is forgotten, so that a glitch in estimation never turns into a lunge.
//
// The push ends when the box is within goal_tolerance_m of the goal, or within give_up_radius_m while the plan no
// longer brings it closer: the node then sends its final command (a stop, marked `final`) and holds the robot still
// until the goal changes. Between iterations a contact supervisor (mppi/contact.h) watches the gap between bumper
// and box: a gap outside finish_radius_m makes the robot drive straight back onto the box; inside it, a gap or a
// stall ends the push.
//
// Example graph snippet:
//   node { name: "mppi" plugin: "mppi"
//          param { key: "goal" value: "5.0, 0.0" }
//          input { port: "state" from: "estimator.state" } }

#include <mppi/contact.h>
#include <mppi/mppi.h>
#include "mppi/planned_rollout.h"
#include "mppi/push_rollout.h"

#include <pnn/model_file.h>
#include <pnn/propagator.h>
#include <pnn/push_state_msg.h>
#include <pushflow/pushflow.h>

#include <memory>
#include <optional>
#include <string>

namespace pushflow {

class MppiNode : public Node {
 public:
  // The parameters. The sampling core's settings, the pushing task and the state checks bind straight to the
  // libraries' own structs; what those keep as vectors (noise, command limits) is kept here as numbers, in the
  // libraries' float.
  struct Options {
    std::string model = "pnn_box.pnn";                        // object dynamics model file (.pnn), found by
                                                              // pushflow::resolve_path (the shared asset)
    pnn::Propagation propagation = pnn::Propagation::kMean;   // how rollouts use the ensemble
    float sigma_v_mps = 0.15f;                                // sampling noise of v, m/s
    float sigma_w_radps = 0.3f;                               // sampling noise of w, rad/s
    float v_min_mps = -0.2f;                                  // lowest forward speed, m/s
    float v_max_mps = 0.8f;                                   // highest forward speed, m/s
    float w_max_radps = 1.0f;                                 // largest |yaw rate|, rad/s
    std::optional<Eigen::Vector2f> contact_offset_m;          // box centre in R while pushing; unset: latched
    mppi::MppiOptions mppi;                                   // horizon, samples, temperature, smoothing
    mppi::PushTask task;                                      // dt_s, goal, costs, lateral tolerance, stop rule,
                                                              // bumper_x_m
    pnn::StateLimits limits;                                  // max_robot_object_distance_m
    std::string object_model = "obj_000001.ply";              // the box's PLY model: its footprint
    double object_metres_per_unit = 0.001;                    // PLY units to metres
    std::optional<Eigen::Vector2d> box_size_m;                // footprint along x_O, y_O, m; unset: the model's
    float bumper_width_m = 0.67f;                             // width of the robot's flat front bumper, m
    mppi::ContactSupervisorOptions supervisor;                // recovery and finish rules
  };

  MppiNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;
  const Options& options() const { return options_; }

 private:
  void stop(ProcessContext& ctx, bool final = false);
  void latch_contact_offset(ProcessContext& ctx, const mppi::PushState& s);
  // The supervisor's call on this state; true when it has sent the command itself (recovery, the approach or the
  // final stop).
  bool supervise(ProcessContext& ctx, const mppi::PushState& s);
  // The recovery command for the box where `contact` sees it; counts and logs a new recovery.
  Eigen::Vector2f recovery(ProcessContext& ctx, mppi::PushMode before, const mppi::ContactMeasurement& contact);

  Options options_;
  InputPort<msg::PushState> state_in_;
  InputPort<msg::Pose> goal_in_;
  OutputPort<msg::Control> cmd_out_;
  OutputPort<mppi::PlannedRollout> rollout_out_;

  pnn::Ensemble model_data_;
  std::unique_ptr<mppi::PushRolloutEvaluator> evaluator_;
  std::unique_ptr<mppi::Mppi> controller_;
  mppi::ContactSupervisor supervisor_;
  bool contact_known_ = false;
  bool finished_ = false;       // the push is over: hold still
  int recoveries_ = 0;          // times the supervisor drove back onto the box
  int64_t plan_stamp_ns_ = -1;  // when the current plan was made; -1: no plan
};

}  // namespace pushflow
