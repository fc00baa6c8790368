// mppi: the pushing controller. Each `state` runs one MPPI iteration over sampled command sequences, rolling the
// robot with unicycle kinematics and the box with the learned ensemble, and sends the plan's first command.
//
//   state (PushState, EXACT) --+
//   goal_pose (Pose, optional) -+--> mppi --> cmd_vel (Control: u_opt, stamped with the state's time)
//                                         --> rollout (PlannedRollout: the optimized plan and its predicted states)
//
// A state that is not ready, not finite or implausible is refused: the robot is told to stop (v = w = 0) and the plan
// is forgotten, so that a glitch in estimation never turns into a lunge.
//
// The push ends when the box is within goal_tolerance_m of the goal, or within give_up_radius_m while the plan no
// longer brings it closer: the node then sends its final command (a stop, marked `final`) and holds the robot still
// until the goal changes.
//
// Example graph snippet:
//   node { name: "mppi" plugin: "mppi"
//          param { key: "goal" value: "5.0, 0.0" }
//          input { port: "state" from: "estimator.state" } }

#include "mppi/planned_rollout.h"
#include "mppi/push_rollout.h"

#include <pushflow/pnn/model_file.h>
#include <pushflow/pnn/push_state_msg.h>
#include <pushflow/pushflow.h>

#include <spdlog/spdlog.h>

#include <memory>

#ifndef PUSHFLOW_MPPI_ASSETS
#error "PUSHFLOW_MPPI_ASSETS must name the plugin's assets folder"
#endif

namespace pushflow {
namespace {

class MppiNode : public Node {
 public:
  MppiNode() {
    state_in_ = declare_input<msg::PushState>("state", "11-D pushing state (W); drives the node");
    goal_in_ = declare_input<msg::Pose>("goal_pose", "goal for the box (W, x and y used); overrides `goal`", false);
    cmd_out_ = declare_output<msg::Control>("cmd_vel", "u_opt: the command to apply until the next state");
    rollout_out_ = declare_output<mppi::PlannedRollout>("rollout", "the optimized plan and its predicted states");
    model_ = declare_param<std::string>("model", PUSHFLOW_MPPI_ASSETS "/pnn_box.pnn",
                                        "object dynamics model file (.pnn); relative paths are from the working directory");
    goal_ = declare_param<std::vector<double>>("goal", {5.0, 0.0}, "goal [x, y] of the box centre in W, metres");
    horizon_ = declare_param<int64_t>("horizon", 20, "planning horizon H, steps", {1, 200});
    samples_ = declare_param<int64_t>("samples", 150, "sampled command sequences per iteration", {2, 100000});
    dt_ = declare_param<double>("dt_s", 0.1, "model step; must match the step the model was trained on", {0.01, 1.0});
    propagation_ = declare_choice("propagation", "mean", {"mean", "ts1", "tsinf"},
                                  "how rollouts use the ensemble (PETS): member mean, or trajectory sampling");
    temperature_ = declare_param<double>("temperature", 0.3, "MPPI temperature lambda", {1e-6, 1e6});
    control_term_ = declare_param<double>("control_term_fraction", 0.1,
                                          "weight of MPPI's control-noise cost term, as a fraction of lambda", {0, 1});
    sigma_v_ = declare_param<double>("sigma_v", 0.15, "sampling noise of v, m/s", {1e-4, 10});
    sigma_w_ = declare_param<double>("sigma_w", 0.3, "sampling noise of w, rad/s", {1e-4, 10});
    v_min_ = declare_param<double>("v_min", -0.2, "lowest forward speed, m/s", {-10, 10});
    v_max_ = declare_param<double>("v_max", 0.8, "highest forward speed, m/s", {-10, 10});
    w_max_ = declare_param<double>("w_max", 1.0, "largest |yaw rate|, rad/s", {1e-3, 20});
    smoothing_ = declare_param<int64_t>("smoothing_window", 1, "odd moving-average window over the plan; 1 = off",
                                        {1, 99});
    w_goal_ = declare_param<double>("cost_goal", 1.0, "running cost per metre box-to-goal, per step", {0, 1e6});
    w_terminal_ = declare_param<double>("cost_terminal", 10.0, "terminal cost per metre box-to-goal", {0, 1e6});
    w_control_ = declare_param<double>("cost_control", 0.1, "cost per (v^2 + w^2), per step", {0, 1e6});
    w_contact_ = declare_param<double>("cost_contact", 20.0, "cost per m^2 of box offset from the contact pose",
                                       {0, 1e6});
    w_alignment_ = declare_param<double>("cost_alignment", 3.0,
                                         "cost per (1 - cos) of the angle between the push line and the box-to-goal "
                                         "line, per step",
                                         {0, 1e6});
    w_disagreement_ = declare_param<double>("cost_disagreement", 50.0,
                                            "cost per m^2 of ensemble position variance, per step", {0, 1e6});
    contact_offset_ = declare_param<std::vector<double>>(
        "contact_offset_m", {}, "box centre [x, y] in the robot frame while pushing; empty: [distance ahead in the first state, 0]");
    lateral_tolerance_ = declare_param<double>("lateral_tolerance_m", 0.1,
                                               "box may drift this far sideways on the bumper at no cost", {0, 10});
    goal_tolerance_ = declare_param<double>("goal_tolerance_m", 0.1, "the push ends with the box this near the goal",
                                            {0, 100});
    give_up_radius_ = declare_param<double>("give_up_radius_m", 0.5,
                                            "... or this near, once the plan brings the box less than "
                                            "min_progress_m closer",
                                            {0, 100});
    min_progress_ = declare_param<double>("min_progress_m", 0.02, "see give_up_radius_m", {0, 100});
    max_distance_ = declare_param<double>("max_robot_object_distance_m", 3.0,
                                          "states with the box farther from the robot are refused", {0.1, 1000});
  }

  Status open(Context& ctx) override {
    PF_RETURN_IF_ERROR(pnn::load_model(ctx.param(model_), &model_data_));
    mppi::MppiOptions options;
    options.horizon_steps = static_cast<int>(ctx.param(horizon_));
    options.num_samples = static_cast<int>(ctx.param(samples_));
    options.temperature = ctx.param(temperature_);
    options.control_term_fraction = ctx.param(control_term_);
    options.noise_sigma << static_cast<float>(ctx.param(sigma_v_)), static_cast<float>(ctx.param(sigma_w_));
    options.u_min << static_cast<float>(ctx.param(v_min_)), -static_cast<float>(ctx.param(w_max_));
    options.u_max << static_cast<float>(ctx.param(v_max_)), static_cast<float>(ctx.param(w_max_));
    options.smoothing_window = static_cast<int>(ctx.param(smoothing_));
    options.seed = ctx.seed();
    Status valid = options.validate();
    if (!valid.ok()) return valid.prepend("parameters: ");
    const std::vector<double>& goal = ctx.param(goal_);
    PF_CHECK(goal.size() == 2) << "parameter goal needs 2 values [x, y], got " << goal.size();
    const std::vector<double>& contact = ctx.param(contact_offset_);
    PF_CHECK(contact.empty() || contact.size() == 2)
        << "parameter contact_offset_m needs 0 or 2 values, got " << contact.size();

    pnn::Propagation mode = pnn::Propagation::kMean;
    pnn::parse_propagation(ctx.param(propagation_), &mode);  // the choice list guarantees a known name
    evaluator_ = std::make_unique<mppi::PushRolloutEvaluator>(&model_data_, mode, ctx.seed() + 1);
    mppi::PushTask task;
    task.dt_s = static_cast<float>(ctx.param(dt_));
    task.goal_xy_m << static_cast<float>(goal[0]), static_cast<float>(goal[1]);
    task.lateral_tolerance_m = static_cast<float>(ctx.param(lateral_tolerance_));
    task.weights.goal = static_cast<float>(ctx.param(w_goal_));
    task.weights.terminal_goal = static_cast<float>(ctx.param(w_terminal_));
    task.weights.control = static_cast<float>(ctx.param(w_control_));
    task.weights.contact = static_cast<float>(ctx.param(w_contact_));
    task.weights.alignment = static_cast<float>(ctx.param(w_alignment_));
    task.weights.disagreement = static_cast<float>(ctx.param(w_disagreement_));
    task.stop.goal_tolerance_m = static_cast<float>(ctx.param(goal_tolerance_));
    task.stop.give_up_radius_m = static_cast<float>(ctx.param(give_up_radius_));
    task.stop.min_progress_m = static_cast<float>(ctx.param(min_progress_));
    contact_known_ = !contact.empty();
    if (contact_known_) task.contact_offset_m << static_cast<float>(contact[0]), static_cast<float>(contact[1]);
    evaluator_->set_task(task);
    limits_.max_robot_object_distance_m = ctx.param(max_distance_);
    controller_ = std::make_unique<mppi::Mppi>(options);
    return Status::Ok();
  }

  Status process(ProcessContext& ctx) override {
    const msg::PushState& state_msg = *ctx.input(state_in_);
    if (const msg::Pose* goal = ctx.input(goal_in_)) {
      mppi::PushTask task = evaluator_->task();
      const Eigen::Vector2f goal_xy(static_cast<float>(goal->position().x()), static_cast<float>(goal->position().y()));
      if (goal_xy != task.goal_xy_m) finished_ = false;  // a new goal: a new push
      task.goal_xy_m = goal_xy;
      evaluator_->set_task(task);
    }
    if (!state_msg.ready()) {
      stop(ctx);
      return Status::Ok();  // the estimator is still starting up: wait, standing still
    }
    mppi::PushState state;
    Status accepted = pnn::state_from_msg(state_msg, limits_, &state);
    if (!accepted.ok()) {
      stop(ctx);
      return accepted.prepend("refused the state, commanding a stop: ");
    }
    if (!contact_known_) latch_contact_offset(ctx, state);

    if (finished_) {
      stop(ctx, /*final=*/true);
      return Status::Ok();
    }
    // Warm start: the previous plan, moved on by the time since it was made (iterations need not be dt apart).
    if (plan_stamp_ns_ >= 0) {
      controller_->shift(static_cast<float>(static_cast<double>(ctx.stamp_ns() - plan_stamp_ns_) * 1e-9 /
                                            evaluator_->task().dt_s));
    }
    evaluator_->set_state(state);
    controller_->optimize(*evaluator_);
    plan_stamp_ns_ = ctx.stamp_ns();
    mppi::PlannedRollout rollout;
    rollout.dt_s = evaluator_->task().dt_s;
    rollout.cost = controller_->min_cost();
    rollout.controls = controller_->nominal();
    evaluator_->rollout_mean(rollout.controls, &rollout.states);
    if (mppi::push_finished(evaluator_->task(), rollout.states)) {
      finished_ = true;
      const Eigen::Vector2f box(state(pnn::kObjectX), state(pnn::kObjectY));
      ctx.log().info("push finished with the box {:.3f} m from the goal: stopping",
                     (box - evaluator_->task().goal_xy_m).norm());
      stop(ctx, /*final=*/true);
      return Status::Ok();
    }
    const Eigen::Vector2f u = controller_->first_control();
    msg::Control cmd;
    cmd.mutable_header()->set_stamp_ns(ctx.stamp_ns());
    cmd.set_v(u(0));
    cmd.set_w(u(1));
    ctx.emit(cmd_out_, std::move(cmd));
    ctx.emit(rollout_out_, std::move(rollout));
    return Status::Ok();
  }

 private:
  void stop(ProcessContext& ctx, bool final = false) {
    controller_->reset();
    plan_stamp_ns_ = -1;
    msg::Control cmd;
    cmd.mutable_header()->set_stamp_ns(ctx.stamp_ns());
    cmd.set_final(final);
    ctx.emit(cmd_out_, std::move(cmd));
  }

  // The robot starts in contact, so the first accepted state shows how far ahead the box sits on the bumper.
  void latch_contact_offset(ProcessContext& ctx, const mppi::PushState& s) {
    mppi::PushTask task = evaluator_->task();
    task.contact_offset_m = mppi::contact_offset_from_state(s);
    evaluator_->set_task(task);
    contact_known_ = true;
    ctx.log().info("contact offset taken from the first state: box at ({:.3f}, {:.3f}) m in the robot frame",
                   task.contact_offset_m.x(), task.contact_offset_m.y());
  }

  InputPort<msg::PushState> state_in_;
  InputPort<msg::Pose> goal_in_;
  OutputPort<msg::Control> cmd_out_;
  OutputPort<mppi::PlannedRollout> rollout_out_;
  Param<std::string> model_, propagation_;
  Param<std::vector<double>> goal_, contact_offset_;
  Param<int64_t> horizon_, samples_, smoothing_;
  Param<double> dt_, temperature_, control_term_, sigma_v_, sigma_w_, v_min_, v_max_, w_max_;
  Param<double> w_goal_, w_terminal_, w_control_, w_contact_, w_alignment_, w_disagreement_, lateral_tolerance_;
  Param<double> goal_tolerance_, give_up_radius_, min_progress_, max_distance_;

  pnn::Ensemble model_data_;
  std::unique_ptr<mppi::PushRolloutEvaluator> evaluator_;
  std::unique_ptr<mppi::Mppi> controller_;
  pnn::StateLimits limits_;
  bool contact_known_ = false;
  bool finished_ = false;  // the push is over: hold still
  int64_t plan_stamp_ns_ = -1;  // when the current plan was made; -1: no plan
};

}  // namespace
}  // namespace pushflow

PUSHFLOW_PLUGIN(pushflow::MppiNode, "MPPI pushing controller with a learned box dynamics ensemble")
