#pragma once
// state_estimator: the 11-D pushing state from timestamped object poses and the robot's state.
//
//   inputs:  object_pose  msg::Pose        T_W_O measurements (EXACT: each one fires the node)
//            robot_state  msg::RobotState  the robot in W (LATEST_BEFORE: the sample at or before the measurement)
//            episode      msg::EpisodeEvent optional (LATEST_BEFORE): each new START forgets the track, so every
//                                          trial gets its own warm-up instead of a jump rejected as outliers
//            track        msg::Scalar      optional (LATEST_BEFORE): the track plugin's track number; the first pose
//                                          of a new one continues the filter if the gate takes it, and restarts it
//                                          at once if not (a box found again elsewhere starts afresh)
//   outputs: state        msg::PushState   robot (x, y, theta, v, w) + object (x, y, theta, vx, vy, omega), W,
//                                          stamped with the measurement's time; `ready` says it may be used
//
// The object part comes from a planar filter (parameter `filter`: "kf", the constant-velocity Kalman filter the
// thesis ran, or "ukf", an unscented filter with constant body-frame velocity), wrapped in PoseTracker (gating,
// restarts, warm-up; see pose_tracker.h). While the tracker is not ready, the emitted object velocities are exactly
// zero and `ready` is false, so a consumer that ignores the flag still never sees start-up velocities; the object
// pose is the filtered pose all the same. `ready` is also false when the robot state is missing, malformed or older
// than max_robot_age_s.
//
// A robot state older than max_robot_age_s on every measurement for clock_offset_timeout_s of graph time (2 s) is
// no passing late sample but a clock offset between the two streams (or a robot stream that stopped): no state would
// ever be ready and the robot would stand still without a word. The node warns once after 1 s of it, then logs an
// error that names the offset (the median lag) and stops the run with it (request_stop, and an error status, so that
// `pushflow run` exits non-zero). It does not shift the stamps to absorb the offset: see README.md, "Clock offsets".
//
// Measurements that are malformed (non-finite, or a quaternion that is no rotation), out of order or too close to
// the previous one produce no output; outliers produce the prediction at their time.
//
// Metrics recorded at close (for `pushflow run --trials`): outliers_rejected, restarts, malformed_poses,
// skipped_poses (out of order, or too close to the previous one), states_without_robot (not ready for want of a
// usable robot state), robot_state_lag_s (the median of how much older the robot state was than the measurement),
// time_to_ready_s (graph time from the first measurement to the first ready state; not recorded if never ready, and
// counted as missing by --trials).
//
// Example config:
//   node { name: "estimator" plugin: "state_estimator" param { key: "filter" value: "kf" }
//          input { port: "object_pose" from: "world.object_pose_gt" }
//          input { port: "robot_state" from: "world.robot_state" } }

#include "pose_tracker.h"
#include "robot_lag_watch.h"

#include <pushflow/pushflow.h>

#include <memory>
#include <optional>

namespace pushflow::estimator {

// The node's settings: the tracker's options (every parameter but max_robot_age_s and clock_offset_timeout_s is bound
// to its field of the same name, see pose_tracker.h), the age limit of the robot state and the watch on its lag.
struct StateEstimatorOptions {
  PoseTrackerOptions tracker;
  double max_robot_age_s = 0.05;  // oldest robot state that is extrapolated and used, s
  double clock_offset_timeout_s = 2.0;  // every measurement older than that for this long stops the run; 0: never
};

class StateEstimatorNode : public Node {
 public:
  StateEstimatorNode();

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The pushing state to emit for the tracker's current estimate.
  msg::PushState make_state(ProcessContext& ctx, const msg::Pose& measurement);
  // Feeds the robot state's lag behind this measurement to the watch: a warning, or the stop of the run (an error).
  Status watch_robot_lag(ProcessContext& ctx);

  StateEstimatorOptions options_;
  InputPort<msg::Pose> object_pose_;
  InputPort<msg::RobotState> robot_state_;
  InputPort<msg::EpisodeEvent> episode_;
  InputPort<msg::Scalar> track_;
  OutputPort<msg::PushState> state_;

  std::unique_ptr<PoseTracker> tracker_;
  std::unique_ptr<RobotLagWatch> lag_watch_;
  int64_t robot_unavailable_ = 0;  // emitted states whose robot part was missing, malformed or stale
  std::optional<int64_t> first_measurement_ns_, first_ready_ns_;
};

}  // namespace pushflow::estimator
