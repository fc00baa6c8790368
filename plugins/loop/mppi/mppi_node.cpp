// mppi: see mppi_node.h.

#include "mppi_node.h"

#include <pushflow/assets.h>
#include <object_model/triangle_mesh.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pushflow {

MppiNode::MppiNode() {
  state_in_ = declare_input<msg::PushState>("state", "11-D pushing state (W); drives the node");
  goal_in_ = declare_input<msg::Pose>("goal_pose", "goal for the box (W, x and y used; e.g. sim_world.goal); "
                                      "overrides `goal` from its first packet on",
                                      InputWiring::latest_before().optional());
  cmd_out_ = declare_output<msg::Control>("cmd_vel", "u_opt: the command to apply until the next state");
  rollout_out_ = declare_output<mppi::PlannedRollout>("rollout", "the optimized plan and its predicted states");
  Options& o = options_;
  bind_param("model", &o.model,
             "object dynamics model file (.pnn): a path, or a shared asset name (pushflow/assets.h)");
  bind_param("goal", &o.task.goal_xy_m, "goal [x, y] of the box centre in W, metres");
  bind_param("horizon", &o.mppi.horizon_steps, "planning horizon H, steps", {1, 200});
  bind_param("samples", &o.mppi.num_samples, "sampled command sequences per iteration", {2, 100000});
  bind_param("dt_s", &o.task.dt_s, "model step; must match the step the model was trained on", {0.01, 1.0});
  bind_choice("propagation", &o.propagation,
              {{"mean", pnn::Propagation::kMean}, {"ts1", pnn::Propagation::kTs1}, {"tsinf", pnn::Propagation::kTsInf}},
              "how rollouts use the ensemble (PETS): member mean, or trajectory sampling");
  bind_param("temperature", &o.mppi.temperature, "MPPI temperature lambda", {1e-6, 1e6});
  bind_param("control_term_fraction", &o.mppi.control_term_fraction,
             "weight of MPPI's control-noise cost term, as a fraction of lambda", {0, 1});
  bind_param("sigma_v_mps", &o.sigma_v_mps, "sampling noise of v, m/s", {1e-4, 10});
  bind_param("sigma_w_radps", &o.sigma_w_radps, "sampling noise of w, rad/s", {1e-4, 10});
  bind_param("v_min_mps", &o.v_min_mps, "lowest forward speed, m/s", {-10, 10});
  bind_param("v_max_mps", &o.v_max_mps, "highest forward speed, m/s", {-10, 10});
  bind_param("w_max_radps", &o.w_max_radps, "largest |yaw rate|, rad/s", {1e-3, 20});
  bind_param("smoothing_window", &o.mppi.smoothing_window, "odd moving-average window over the plan; 1 = off",
             {1, 99});
  bind_param("cost_goal", &o.task.weights.goal, "running cost per metre box-to-goal, per step", {0, 1e6});
  bind_param("cost_terminal", &o.task.weights.terminal_goal, "terminal cost per metre box-to-goal", {0, 1e6});
  bind_param("cost_control", &o.task.weights.control, "cost per (v^2 + w^2), per step", {0, 1e6});
  bind_param("cost_contact", &o.task.weights.contact, "cost per m^2 of box offset from the contact pose", {0, 1e6});
  bind_param("cost_separation", &o.task.weights.separation,
             "cost per m^2 the box sits farther ahead than the contact offset (a gap opening at the bumper), per step, "
             "on top of cost_contact",
             {0, 1e6});
  bind_param("cost_alignment", &o.task.weights.alignment,
             "cost per (1 - cos) of the angle between the push line and the box-to-goal line, per step", {0, 1e6});
  bind_param("cost_disagreement", &o.task.weights.disagreement,
             "cost per m^2 of ensemble position variance, per step", {0, 1e6});
  bind_param("contact_offset_m", &o.contact_offset_m,
             "box centre [x, y] in the robot frame while pushing; empty: [distance ahead in the first state, 0]");
  bind_param("lateral_tolerance_m", &o.task.lateral_tolerance_m,
             "box may drift this far sideways on the bumper at no cost", {0, 10});
  bind_param("goal_tolerance_m", &o.task.stop.goal_tolerance_m, "the push ends with the box this near the goal",
             {0, 100});
  bind_param("give_up_radius_m", &o.task.stop.give_up_radius_m,
             "... or this near, once the plan brings the box less than min_progress_m closer", {0, 100});
  bind_param("min_progress_m", &o.task.stop.min_progress_m, "see give_up_radius_m", {0, 100});
  bind_param("max_robot_object_distance_m", &o.limits.max_robot_object_distance_m,
             "states with the box farther from the robot are refused", {0.1, 1000});
  bind_param("object_model", &o.object_model,
             "PLY model of the pushed box (a path or a shared asset, as the estimators read it): its footprint");
  bind_param("object_metres_per_unit", &o.object_metres_per_unit, "PLY units to metres", {1e-6, 1e3});
  bind_param("box_size_m", &o.box_size_m,
             "box footprint [x_O, y_O], m, for the bumper-box gap; empty = object_model's extent");
  bind_param("bumper_x_m", &o.task.geometry.bumper_x_m, "the flat front bumper's distance ahead of the robot's centre, m", {0, 10});
  bind_param("bumper_width_m", &o.bumper_width_m, "the bumper's width, m", {0.01, 10});
  bind_param("separation_gap_m", &o.supervisor.separation_gap_m,
             "a bumper-box gap wider than this puts the contact at risk: recovery, or inside finish_radius_m the end "
             "of the push, m",
             {0.001, 1});
  bind_param("touch_gap_m", &o.supervisor.touch_gap_m,
             "a bumper-box gap wider than this is no contact (sim_world ends a trial after 1 s of a gap >= 1 cm), m",
             {0.0, 1});
  bind_param("separation_s", &o.supervisor.separation_s,
             "no contact (touch_gap_m) for this long puts it at risk as a wide gap does; 0 = off, s", {0, 100});
  bind_param("rejoin_gap_m", &o.supervisor.rejoin_gap_m, "recovery ends once the gap is this small, m", {0, 1});
  bind_param("finish_radius_m", &o.supervisor.finish_radius_m,
             "inside this box-to-goal distance a gap or a stall ends the push instead of a recovery; 0 = never, m",
             {0, 100});
  bind_param("stall_s", &o.supervisor.stall_s,
             "inside finish_radius_m, the push ends after the box has come no stall_progress_m closer for this long, s",
             {0.1, 1000});
  bind_param("stall_progress_m", &o.supervisor.stall_progress_m, "see stall_s, m", {0, 10});
  bind_param("recovery_speed_mps", &o.supervisor.recovery_speed_mps,
             "forward speed while driving back onto the box, m/s", {0, 10});
  bind_param("recovery_gain", &o.supervisor.recovery_gain,
             "yaw rate per rad of the box's bearing while driving back onto it, 1/s", {0, 100});
  bind_param("recovery_max_s", &o.supervisor.recovery_max_s,
             "a recovery that has not closed the gap after this long hands back to MPPI, s", {0.01, 100});
  bind_param("approach_radius_m", &o.supervisor.approach_radius_m,
             "a stall outside finish_radius_m but within this distance of the goal ends MPPI's part: the robot "
             "pushes straight on, turning towards the goal, until the box is inside finish_radius_m; 0 = off, m",
             {0, 100});
  bind_param("approach_speed_mps", &o.supervisor.approach_speed_mps, "forward speed of that approach, m/s", {0, 10});
  bind_param("approach_gain", &o.supervisor.approach_gain,
             "yaw rate per rad of the goal's bearing from the box during the approach, 1/s", {0, 100});
  bind_param("approach_w_radps", &o.supervisor.approach_w_radps, "largest |yaw rate| of the approach, rad/s",
             {0, 20});
}

Status MppiNode::open(Context& ctx) {
  // Rollouts step the model at dt_s: another step than the one it learnt would predict the wrong motion.
  std::string model_path;
  PF_RETURN_IF_ERROR(pnn::load_model_for_step(options_.model, options_.task.dt_s, &model_data_, &model_path));
  if (model_data_.step_s == 0)
    ctx.log().warn("the model {} does not record its training step (a version 1 file): dt_s = {} s is not checked",
                   model_path, options_.task.dt_s);
  mppi::MppiOptions mppi_options = options_.mppi;
  mppi_options.noise_sigma << options_.sigma_v_mps, options_.sigma_w_radps;
  mppi_options.u_min << options_.v_min_mps, -options_.w_max_radps;
  mppi_options.u_max << options_.v_max_mps, options_.w_max_radps;
  mppi_options.seed = ctx.seed();
  Status valid = mppi_options.validate();
  if (!valid.ok()) return valid.prepend("parameters: ");

  Eigen::Vector2d box_size_m;
  if (options_.box_size_m) {
    box_size_m = *options_.box_size_m;
    PF_CHECK(box_size_m.x() > 0 && box_size_m.y() > 0)
        << "parameter box_size_m needs two positive values [x_O, y_O], got " << box_size_m.transpose();
  } else {
    object_model::TriangleMesh mesh;
    PF_RETURN_IF_ERROR(object_model::read_object_model(options_.object_model, options_.object_metres_per_unit,
                                                        "object_model", &mesh));
    box_size_m = (mesh.max_corner_m() - mesh.min_corner_m()).head<2>();
  }
  PF_CHECK(options_.supervisor.rejoin_gap_m < options_.supervisor.separation_gap_m)
      << "parameter rejoin_gap_m (" << options_.supervisor.rejoin_gap_m << ") must be below separation_gap_m ("
      << options_.supervisor.separation_gap_m << ")";

  evaluator_ = std::make_unique<mppi::PushRolloutEvaluator>(&model_data_, options_.propagation, ctx.seed() + 1);
  mppi::PushTask task = options_.task;
  task.geometry.bumper_half_width_m = options_.bumper_width_m / 2;
  task.geometry.box_half_size_m = (box_size_m / 2).cast<float>();
  supervisor_ = mppi::ContactSupervisor(options_.supervisor);
  contact_known_ = options_.contact_offset_m.has_value();
  if (contact_known_) task.contact_offset_m = *options_.contact_offset_m;
  evaluator_->set_task(task);
  controller_ = std::make_unique<mppi::Mppi>(mppi_options);
  return Status::Ok();
}

Status MppiNode::process(ProcessContext& ctx) {
  const msg::PushState& state_msg = *ctx.input(state_in_);
  if (const msg::Pose* goal = ctx.input(goal_in_)) {
    mppi::PushTask task = evaluator_->task();
    const Eigen::Vector2f goal_xy(static_cast<float>(goal->position().x()), static_cast<float>(goal->position().y()));
    if (goal_xy != task.goal_xy_m) {  // a new goal: a new push
      finished_ = false;
      supervisor_.reset();
    }
    task.goal_xy_m = goal_xy;
    evaluator_->set_task(task);
  }
  if (!state_msg.ready()) {
    stop(ctx);
    return Status::Ok();  // the estimator is still starting up: wait, standing still
  }
  mppi::PushState state;
  Status accepted = pnn::state_from_msg(state_msg, options_.limits, &state);
  if (!accepted.ok()) {
    stop(ctx);
    return accepted.prepend("refused the state, commanding a stop: ");
  }
  if (!contact_known_) latch_contact_offset(ctx, state);

  if (finished_) {
    stop(ctx, /*final=*/true);
    return Status::Ok();
  }
  if (supervise(ctx, state)) return Status::Ok();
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
  cmd.set_v(u(0));
  cmd.set_w(u(1));
  ctx.emit(cmd_out_, std::move(cmd));
  ctx.emit(rollout_out_, std::move(rollout));
  return Status::Ok();
}

Status MppiNode::close(Context& ctx) {
  ctx.record_metric("recoveries", recoveries_);  // how often the supervisor drove back onto the box
  return Status::Ok();
}

void MppiNode::stop(ProcessContext& ctx, bool final) {
  controller_->reset();
  plan_stamp_ns_ = -1;
  msg::Control cmd;
  cmd.set_final(final);
  ctx.emit(cmd_out_, std::move(cmd));
}

bool MppiNode::supervise(ProcessContext& ctx, const mppi::PushState& s) {
  const mppi::PushTask& task = evaluator_->task();
  // x, y and yaw of the robot and of the box are consecutive in the state (pnn/push_features.h).
  const mppi::ContactMeasurement contact = mppi::measure_contact(
      task.geometry, s.segment<3>(pnn::kRobotX), s.segment<3>(pnn::kObjectX), task.goal_xy_m);
  const float gap = contact.gap_m, to_goal = contact.goal_distance_m;
  const mppi::PushMode before = supervisor_.mode();
  const mppi::PushMode mode = supervisor_.update(static_cast<double>(ctx.stamp_ns()) * 1e-9, gap, to_goal);
  if (mode == mppi::PushMode::kFinish) {
    finished_ = true;
    ctx.log().info("push finished with the box {:.3f} m from the goal: {} (gap {:.3f} m): stopping", to_goal,
                   supervisor_.reason(), gap);
    stop(ctx, /*final=*/true);
    return true;
  }
  if (mode == mppi::PushMode::kPush) return false;
  controller_->reset();  // MPPI starts from a fresh plan once it is back in charge
  plan_stamp_ns_ = -1;
  Eigen::Vector2f u;
  if (mode == mppi::PushMode::kApproach) {
    if (before != mppi::PushMode::kApproach && before != mppi::PushMode::kRecover) {
      ctx.log().info("{} (box {:.3f} m from the goal): pushing straight for the goal", supervisor_.reason(), to_goal);
    }
    u = supervisor_.approach_command(contact.goal_from_box_R);
  } else {
    u = recovery(ctx, before, contact);
  }
  msg::Control cmd;
  cmd.set_v(std::clamp(u(0), options_.v_min_mps, options_.v_max_mps));
  cmd.set_w(u(1));
  ctx.emit(cmd_out_, std::move(cmd));
  return true;
}

Eigen::Vector2f MppiNode::recovery(ProcessContext& ctx, mppi::PushMode before,
                                   const mppi::ContactMeasurement& contact) {
  if (before != mppi::PushMode::kRecover) {
    ++recoveries_;
    ctx.log().info("{} (gap {:.3f} m, box {:.3f} m from the goal, at ({:.3f}, {:.3f}) m in the robot frame, "
                   "turned {:.1f} deg): driving back onto the box",
                   supervisor_.reason(), contact.gap_m, contact.goal_distance_m, contact.forward_m,
                   contact.lateral_m, contact.relative_yaw_rad * 180.0 / M_PI);
  }
  return supervisor_.recovery_command(contact.forward_m, contact.lateral_m, options_.w_max_radps);
}

// The robot starts in contact, so the first accepted state shows how far ahead the box sits on the bumper.
void MppiNode::latch_contact_offset(ProcessContext& ctx, const mppi::PushState& s) {
  mppi::PushTask task = evaluator_->task();
  task.contact_offset_m = mppi::contact_offset_from_state(s);
  evaluator_->set_task(task);
  contact_known_ = true;
  ctx.log().info("contact offset taken from the first state: box at ({:.3f}, {:.3f}) m in the robot frame",
                 task.contact_offset_m.x(), task.contact_offset_m.y());
}

}  // namespace pushflow
