#include "state_estimator_node.h"

#include "robot_state_at.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace pushflow::estimator {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The planar measurement (x, y, yaw) of a pose; NaN where the pose has non-finite numbers (its height too, which the
// plane ignores) or a quaternion that is no rotation (is_rotation), which the tracker rejects as malformed.
Eigen::Vector3d planar_measurement(const msg::Pose& pose) {
  const auto& q = pose.orientation();
  const double yaw = is_rotation(q) ? yaw_of(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())) : NAN;
  const double x = std::isfinite(pose.position().z()) ? pose.position().x() : NAN;
  return Eigen::Vector3d(x, pose.position().y(), yaw);
}

}  // namespace

StateEstimatorNode::StateEstimatorNode() {
  object_pose_ = declare_input<msg::Pose>("object_pose", "T_W_O pose measurements; each one fires the node");
  robot_state_ = declare_input<msg::RobotState>("robot_state", "robot state in W: the sample at or before the measurement",
                                                InputWiring::latest_before());
  episode_ = declare_input<msg::EpisodeEvent>(
      "episode", "episode events; a new START forgets the track and restarts the warm-up",
      InputWiring::latest_before().optional());
  track_ = declare_input<msg::Scalar>(
      "track", "the number of the track the poses belong to (the track plugin); a new one's first pose continues the "
               "filter if the gate takes it, else restarts it",
      InputWiring::latest_before().optional());
  state_ = declare_output<msg::PushState>(
      "state", "11-D pushing state in W at the measurement's time; object velocities are 0 while ready is false");

  PoseTrackerOptions& t = options_.tracker;
  bind_choice("filter", &t.filter,
              {{"kf", filters::FilterKind::kConstantVelocityKf}, {"ukf", filters::FilterKind::kBodyVelocityUkf}},
              "kf: linear constant-velocity Kalman filter in W (the thesis); ukf: unscented Kalman filter, constant "
              "velocity in the object's frame (follows turns)");
  bind_param("accel_std_mps2", &t.noise.accel_std_mps2,
             "process noise: white linear acceleration; velocity std grows by this * sqrt(dt_s)", {0.0, 100.0});
  bind_param("angular_accel_std_radps2", &t.noise.angular_accel_std_radps2,
             "process noise: white angular acceleration (rad/s^2, same form)", {0.0, 100.0});
  bind_param("position_std_m", &t.noise.position_std_m, "measurement noise of x and y (m)", {1e-6, 10.0});
  bind_param("yaw_std_rad", &t.noise.yaw_std_rad, "measurement noise of the yaw (rad)", {1e-6, 3.2});
  bind_param("initial_velocity_std_mps", &t.noise.initial_velocity_std_mps,
             "prior std of vx, vy when a track starts (mean 0)", {1e-6, 100.0});
  bind_param("initial_omega_std_radps", &t.noise.initial_omega_std_radps,
             "prior std of omega when a track starts (mean 0)", {1e-6, 100.0});
  bind_param("gate_chi2", &t.gate_chi2,
             "outlier gate on the squared Mahalanobis distance of a pose (3 dof; 16.27 = p 0.001, 11.34 = p 0.01); "
             "a huge value turns gating off",
             {0.1, kInf});
  bind_param("max_consecutive_rejections", &t.max_consecutive_rejections,
             "after this many outliers in a row a ready track restarts at the latest pose (before ready, one outlier "
             "restarts it)",
             {1, 1000});
  bind_param("warmup_count", &t.warmup_count, "consistent estimates in a row needed before ready (0: ready at once)",
             {0, 1000});
  bind_param("settle_tolerance", &t.settle_tolerance,
             "over a run of consistent estimates the velocity std may shrink by at most this fraction (it has "
             "converged)",
             {1e-3, 1.0});
  bind_param("settled_velocity_std_mps", &t.settled_velocity_std_mps,
             "a consistent estimate has vx, vy std at most this (m/s)", {1e-6, 100.0});
  bind_param("settled_omega_std_radps", &t.settled_omega_std_radps,
             "a consistent estimate has omega std at most this (rad/s)", {1e-6, 100.0});
  bind_param("max_speed_mps", &t.max_speed_mps,
             "an estimate faster than this is implausible: the track restarts (m/s)", {1e-3, 1000.0});
  bind_param("max_omega_radps", &t.max_omega_radps,
             "an estimate turning faster than this is implausible: the track restarts (rad/s)", {1e-3, 1000.0});
  bind_param("min_dt_s", &t.min_dt_s, "measurements closer than this to the previous one are skipped (s)",
             {0.0, 1.0});
  bind_param("max_gap_s", &t.max_gap_s,
             "after a gap longer than this between measurements the track restarts (s); must exceed min_dt_s",
             {1e-3, 1e6});
  bind_param("max_robot_age_s", &options_.max_robot_age_s,
             "the robot state may be at most this much older than the measurement; it is extrapolated over the gap, "
             "and an older one makes the output not ready (s)",
             {0.0, 10.0});
  bind_param("clock_offset_timeout_s", &options_.clock_offset_timeout_s,
             "stop the run with an error once the robot state has been older than max_robot_age_s on every "
             "measurement for this long (a clock offset between the streams, or a stopped robot stream), with a "
             "warning at 1 s or half of it; graph time, s; 0 = never stop (the warning stays)",
             {0.0, 1e6});
}

Status StateEstimatorNode::open(Context&) {
  const PoseTrackerOptions& t = options_.tracker;
  PF_CHECK(t.max_gap_s > t.min_dt_s)
      << "parameter max_gap_s (" << t.max_gap_s << ") must exceed min_dt_s (" << t.min_dt_s << ")";
  tracker_ = std::make_unique<PoseTracker>(t);
  robot_unavailable_ = 0;
  first_measurement_ns_.reset();
  first_ready_ns_.reset();
  RobotLagWatchOptions lag;
  lag.max_lag_s = options_.max_robot_age_s;
  lag.timeout_s = options_.clock_offset_timeout_s;
  lag.warn_after_s = lag.timeout_s > 0 ? std::min(1.0, 0.5 * lag.timeout_s) : 1.0;
  lag_watch_ = std::make_unique<RobotLagWatch>(lag);
  return Status::Ok();
}

Status StateEstimatorNode::process(ProcessContext& ctx) {
  const msg::Pose& pose = *ctx.input(object_pose_);
  PF_CHECK(tracker_ != nullptr) << "process() before open()";

  // The episode input holds its last event for every later measurement: only a START not seen before restarts.
  const msg::EpisodeEvent* episode = ctx.input(episode_);
  if (episode && ctx.is_new(episode_) && episode->kind() == msg::EpisodeEvent::START) {
    if (tracker_->has_track())
      ctx.log().info("episode started at {} ns: track reset", *ctx.input_stamp_ns(episode_));
    tracker_->reset();
  }
  // A new track (the box found again): its first pose continues the filter when the gate takes it (a short loss,
  // the box where the filter has it, so the loop resumes at once), and restarts the filter when not (the box found
  // elsewhere), at once instead of after max_consecutive_rejections outliers.
  const bool new_track = ctx.input(track_) && ctx.is_new(track_) && tracker_->has_track();
  MeasurementOutcome outcome = tracker_->add_measurement(ctx.stamp_ns(), planar_measurement(pose));
  if (new_track && outcome == MeasurementOutcome::kRejectedOutlier) {
    ctx.log().info("track {} from {} ns: the box is not where the filter has it; filter restarted",
                   ctx.input(track_)->value(), ctx.stamp_ns());
    tracker_->reset();
    outcome = tracker_->add_measurement(ctx.stamp_ns(), planar_measurement(pose));
  }
  switch (outcome) {
    case MeasurementOutcome::kStarted:
    case MeasurementOutcome::kAccepted:
      break;
    case MeasurementOutcome::kRestartedAfterRejections:
    case MeasurementOutcome::kRestartedAfterGap:
    case MeasurementOutcome::kRestartedImplausible:
      ctx.log().info("object_pose at {} ns: track {}", ctx.stamp_ns(), to_string(outcome));
      break;
    case MeasurementOutcome::kRejectedMalformed:
      ctx.log().warn("object_pose at {} ns is malformed (non-finite position or a quaternion that is no rotation); "
                     "ignored",
                     ctx.stamp_ns());
      break;
    default:
      ctx.log().debug("object_pose at {} ns {} (gate distance {:.2f}; {} outliers so far)", ctx.stamp_ns(),
                      to_string(outcome), tracker_->last_gate_distance(), tracker_->counters().rejected_outliers);
      break;
  }
  if (has_estimate_at_measurement(outcome)) {
    msg::PushState state = make_state(ctx, pose);
    if (!first_measurement_ns_) first_measurement_ns_ = ctx.stamp_ns();
    if (state.ready() && !first_ready_ns_) first_ready_ns_ = ctx.stamp_ns();
    ctx.emit(state_, std::move(state));
  }
  return watch_robot_lag(ctx);
}

Status StateEstimatorNode::watch_robot_lag(ProcessContext& ctx) {
  const msg::RobotState* robot = ctx.input(robot_state_);
  if (!robot || !is_finite(*robot)) return Status::Ok();  // no lag to measure; counted as states_without_robot
  const int64_t robot_ns = *ctx.input_stamp_ns(robot_state_);
  const LagVerdict verdict = lag_watch_->add(ctx.stamp_ns(), robot_ns);
  if (verdict == LagVerdict::kFine) return Status::Ok();

  const RobotLagWatch& w = *lag_watch_;
  // The offset as measured, with what it is measured over and against, so that the message can be acted on.
  const std::string measured = fmt::format(
      "object poses are stamped {:.3f} s after the newest robot state (median of the last {} measurements), more "
      "than max_robot_age_s {} s on every measurement for {:.1f} s ({} measurements)",
      w.stretch_median_lag_s(), w.stretch_median_of(), options_.max_robot_age_s, w.stretch_s(), w.stretch_count());
  const std::string cause =
      w.robot_advanced_in_stretch()
          ? std::string("the two streams' clocks disagree: synchronise them (e.g. chrony on both machines) or "
                        "correct the stamps where they are made (plugins/loop/state_estimator/README.md, \"Clock "
                        "offsets\")")
          : fmt::format("no robot state newer than {:.3f} s arrived in that time: is the robot stream running?",
                        1e-9 * static_cast<double>(robot_ns));
  if (verdict == LagVerdict::kWarn) {
    ctx.log().warn("{}: no state is ready, so nothing is planned; {}{}", measured, cause,
                   options_.clock_offset_timeout_s > 0
                       ? fmt::format(" (the run stops after clock_offset_timeout_s {} s of it)",
                                     options_.clock_offset_timeout_s)
                       : std::string());
    return Status::Ok();
  }
  const std::string what = fmt::format("{}: no state was ready, so the robot stood still; {} (clock_offset_timeout_s "
                                       "{}): stopping",
                                       measured, cause, options_.clock_offset_timeout_s);
  ctx.log().error("{}", what);
  ctx.request_stop(what);
  return Status::Error(what);
}

msg::PushState StateEstimatorNode::make_state(ProcessContext& ctx, const msg::Pose& measurement) {
  const filters::PlanarMotion m = tracker_->estimate();
  msg::PushState out;
  out.mutable_header()->set_frame_id(measurement.header().frame_id());

  msg::ObjectState* object = out.mutable_object();
  *object->mutable_header() = out.header();
  object->set_x(m.pose(0));
  object->set_y(m.pose(1));
  object->set_theta(m.pose(2));
  if (tracker_->ready()) {
    object->set_vx(m.velocity(0));
    object->set_vy(m.velocity(1));
    object->set_omega(m.velocity(2));
  }  // else the velocities stay 0: start-up velocities never leave the node

  bool robot_ok = false;
  if (const msg::RobotState* robot = ctx.input(robot_state_)) {
    const int64_t sample_ns = *ctx.input_stamp_ns(robot_state_);
    const double age_s = 1e-9 * static_cast<double>(ctx.stamp_ns() - sample_ns);
    if (!is_finite(*robot)) {
      ctx.log().warn("robot_state at {} ns has non-finite values; state marked not ready", sample_ns);
    } else if (age_s > options_.max_robot_age_s) {
      ctx.log().debug("robot_state is {:.3f} s older than the object measurement; state marked not ready", age_s);
    } else {
      *out.mutable_robot() = robot_state_at(*robot, sample_ns, ctx.stamp_ns(), options_.max_robot_age_s);
      robot_ok = true;
    }
    if (!robot_ok) *out.mutable_robot() = *robot;
  }
  if (!robot_ok) ++robot_unavailable_;
  out.set_ready(tracker_->ready() && robot_ok);
  return out;
}

Status StateEstimatorNode::close(Context& ctx) {
  if (tracker_) {
    const TrackerCounters& c = tracker_->counters();
    ctx.log().info("{} measurements accepted, {} outliers rejected, {} restarts, {} skipped, {} malformed, {} states "
                   "without a usable robot state",
                   c.accepted, c.rejected_outliers, c.restarts, c.skipped, c.malformed, robot_unavailable_);
    ctx.record_metric("outliers_rejected", static_cast<double>(c.rejected_outliers));
    ctx.record_metric("restarts", static_cast<double>(c.restarts));
    ctx.record_metric("malformed_poses", static_cast<double>(c.malformed));
    ctx.record_metric("skipped_poses", static_cast<double>(c.skipped));
    ctx.record_metric("states_without_robot", static_cast<double>(robot_unavailable_));
    if (const std::optional<double> lag = lag_watch_->run_median_lag_s())
      ctx.record_metric("robot_state_lag_s", *lag);
    if (first_ready_ns_ && first_measurement_ns_)  // never ready: no figure, rather than a marker that averages in
      ctx.record_metric("time_to_ready_s", 1e-9 * static_cast<double>(*first_ready_ns_ - *first_measurement_ns_));
  }
  return Status::Ok();
}

}  // namespace pushflow::estimator
