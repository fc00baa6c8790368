#pragma once
// state_estimator: the 11-D pushing state from timestamped object poses and the robot's state.
//
//   inputs:  object_pose  msg::Pose        T_W_O measurements (EXACT: each one fires the node)
//            robot_state  msg::RobotState  the robot in W (wire with policy LATEST_BEFORE)
//            episode      msg::EpisodeEvent optional (LATEST_BEFORE): each new START forgets the track, so every
//                                          trial gets its own warm-up instead of a jump rejected as outliers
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
// Measurements that are malformed (non-finite, or a quaternion that is no rotation), out of order or too close to
// the previous one produce no output; outliers produce the prediction at their time.
//
// Metrics recorded at close (for `pushflow run --trials`): outliers_rejected, restarts, malformed_poses,
// time_to_ready_s (graph time from the first measurement to the first ready state; -1 if never ready).
//
// Example config:
//   node { name: "estimator" plugin: "state_estimator" param { key: "filter" value: "kf" }
//          input { port: "object_pose" from: "world.object_pose_gt" }
//          input { port: "robot_state" from: "world.robot_state" policy: LATEST_BEFORE } }

#include "pose_tracker.h"

#include <pushflow/pushflow.h>

#include <memory>
#include <optional>

namespace pushflow::estimator {

class StateEstimatorNode : public Node {
 public:
  StateEstimatorNode();

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The pushing state to emit for the tracker's current estimate.
  msg::PushState make_state(ProcessContext& ctx, const msg::Pose& measurement);

  InputPort<msg::Pose> object_pose_;
  InputPort<msg::RobotState> robot_state_;
  InputPort<msg::EpisodeEvent> episode_;
  OutputPort<msg::PushState> state_;

  Param<std::string> filter_;
  Param<double> accel_std_mps2_, angular_accel_std_radps2_;
  Param<double> position_std_m_, yaw_std_rad_;
  Param<double> initial_velocity_std_mps_, initial_omega_std_radps_;
  Param<double> gate_chi2_;
  Param<int64_t> max_consecutive_rejections_, warmup_count_;
  Param<double> settle_tolerance_, settled_velocity_std_mps_, settled_omega_std_radps_;
  Param<double> max_speed_mps_, max_omega_radps_;
  Param<double> min_dt_s_, max_gap_s_;
  Param<double> max_robot_age_s_;

  std::unique_ptr<PoseTracker> tracker_;
  int64_t robot_unavailable_ = 0;  // emitted states whose robot part was missing, malformed or stale
  std::optional<int64_t> last_episode_start_ns_;
  std::optional<int64_t> first_measurement_ns_, first_ready_ns_;
};

}  // namespace pushflow::estimator
