#pragma once
// Step-log rows (pnn/step_log.h) from recorded poses and commands: what pushflow-bag-to-steplog makes of a bag.
//
// A robot's recording has the robot and box poses at the motion-capture rate and the commands at the controller's;
// the step log wants, at each command, the planar state of both (pose and velocity) and the command. So:
//   1. the pose streams are cut into episodes where a stream has a gap (max_gap_s) or jumps (a reset of the world, a
//      robot carried back to its start: jump_m, jump_rad between consecutive poses);
//   2. every command inside an episode, with poses on both sides of it, becomes a row: the poses interpolated at the
//      command's stamp (position linearly, yaw along the shorter arc), the velocities as central differences over
//      +-velocity_window_s within the episode (one-sided at its ends);
//   3. the robot's velocity is expressed as the step log has it (v along its heading, w its yaw rate), the box's in
//      W (vx, vy, omega).
// Yaw is wrapped to [-pi, pi], as the simulated world's states are.
//
// Threading: thread-compatible (free functions on values).

#include <pnn/push_features.h>
#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::bag_to_steplog {

// A planar pose at a stamp: x, y (m), yaw (rad) in W.
struct PlanarStamped {
  int64_t t_ns = 0;
  double x = 0, y = 0, yaw = 0;
};

struct CommandStamped {
  int64_t t_ns = 0;
  double v = 0, w = 0;  // m/s, rad/s
};

struct PushesOptions {
  double velocity_window_s = 0.02;  // half-width of the central difference
  double max_gap_s = 0.5;           // a pose stream silent this long ends the episode
  double jump_m = 0.25;             // consecutive poses this far apart start a new episode ...
  double jump_rad = 0.5;            // ... or this far turned
};

struct StepRow {
  int episode = 0;
  double t_s = 0;
  Eigen::Matrix<float, pnn::kStateDim, 1> state;
  float u_v = 0, u_w = 0;
};

struct PushesSummary {
  int episodes = 0;              // episodes with at least one row
  int commands_used = 0;
  int commands_outside = 0;      // commands with no poses around them (before, after or between episodes)
};

// The rows of every command, in stamp order. robot, object and commands must each be in stamp order (a bag's topic
// is); an error names the first stream that is not, or a stream that is empty.
Status pushes_from_poses(const std::vector<PlanarStamped>& robot, const std::vector<PlanarStamped>& object,
                         const std::vector<CommandStamped>& commands, const PushesOptions& options,
                         std::vector<StepRow>* rows, PushesSummary* summary);

}  // namespace pushflow::bag_to_steplog
