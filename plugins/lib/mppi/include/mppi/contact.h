#pragma once
// Contact between the robot's bumper and the box, as the pushing controller sees it, and the supervisor that watches
// it between MPPI iterations.
//
// measure_contact: what the supervisor and its commands read from one state: the box centre in the robot frame,
// the bumper-box gap (bumper_gap_m), the box's distance to the goal and the goal's direction from the box in the
// robot frame.
//
// bumper_gap_m: the distance between the flat front bumper (a segment across the robot's front) and the box's
// footprint (a rectangle), from the box pose in the robot frame. Negative when a box corner lies behind the bumper
// line within its width (the box pressed into it, or a state that does not quite fit the geometry); it is the
// quantity the world's contact test uses, minus the robot's sides.
//
// ContactSupervisor: a small state machine fed once per control iteration with the measured gap and the box's
// distance to the goal. It answers what the node does next:
//
//   kPush     MPPI plans and its first command goes out (the normal case).
//   kRecover  a gap has opened outside the finish radius (wider than separation_gap_m, or wider than touch_gap_m
//             for separation_s): the robot drives straight back onto the box (recovery_command) until the gap
//             closes below rejoin_gap_m, then MPPI starts again from a fresh plan. Contact must come back within
//             the world's grace time (sim_world ends a trial once the gap has stayed >= 1 cm for 1 s), so this is a
//             short, direct move.
//   kApproach the box has come no stall_progress_m closer for stall_s outside the finish radius but within
//             approach_radius_m (MPPI is stuck in a plan that only corrects): the robot pushes on at
//             approach_speed_mps, turning at most approach_w_radps towards the line from the box to the goal
//             (approach_command), until the box is inside the finish radius. A gap during it is recovered as in
//             kPush, then the approach goes on. MPPI does not plan again in this push.
//   kFinish   the push is over: inside finish_radius_m either a gap has opened (pushing on would chase a box that
//             is no longer on the bumper) or the box has not come stall_progress_m closer to the goal for stall_s
//             (the controller is only correcting, and each correction risks the contact), or the approach has
//             brought the box inside. The node then sends its final stop. Terminal until reset().
//
// Threading: thread-compatible.

#include <Eigen/Core>

namespace pushflow::mppi {

struct ContactGeometry {
  float bumper_x_m = 0.495f;                     // bumper line ahead of the robot's centre (R), m
  float bumper_half_width_m = 0.335f;            // half the bumper's width, m
  Eigen::Vector2f box_half_size_m{0.245f, 0.165f};  // half the box footprint along x_O, y_O, m
};

// Box centre (forward, lateral) in the robot frame and the box yaw relative to the robot's, rad.
float bumper_gap_m(const ContactGeometry& geometry, float forward_m, float lateral_m, float relative_yaw_rad);

// One state's contact, in the robot frame R (+x ahead, +y to the left).
struct ContactMeasurement {
  float forward_m = 0;              // box centre in R
  float lateral_m = 0;
  float relative_yaw_rad = 0;       // box yaw minus robot yaw, unwrapped
  float gap_m = 0;                  // bumper_gap_m
  float goal_distance_m = 0;        // box centre to the goal, m
  Eigen::Vector2f goal_from_box_R;  // the goal minus the box centre, in R
};

// Inputs: the planar poses (x m, y m, yaw rad) of the robot and of the box in the world frame W, and the goal in W.
ContactMeasurement measure_contact(const ContactGeometry& geometry, const Eigen::Vector3f& robot_W,
                                   const Eigen::Vector3f& box_W, const Eigen::Vector2f& goal_W);

struct ContactSupervisorOptions {
  float separation_gap_m = 0.03f;   // a gap wider than this means contact is at risk
  float touch_gap_m = 0.01f;        // a gap wider than this is no contact (sim_world's test) ...
  float separation_s = 0.5f;        // ... and no contact for this long is a risk too; 0 = off
  float rejoin_gap_m = 0.005f;      // recovery ends once the gap is this small
  float finish_radius_m = 0.9f;     // inside this box-to-goal distance, risk or a stall ends the push; 0 = never
  float stall_s = 1.5f;             // no progress for this long inside finish_radius_m ends the push
  float stall_progress_m = 0.02f;   // what counts as progress towards the goal
  float recovery_speed_mps = 0.3f;  // forward speed while driving back onto the box
  float recovery_gain = 1.5f;       // yaw rate per rad of the box's bearing while recovering, 1/s
  float recovery_max_s = 1.5f;      // a recovery that has not closed the gap by then gives way to MPPI again
  float approach_radius_m = 2.0f;   // a stall within this distance, outside finish_radius_m, starts kApproach; 0 = off
  float approach_speed_mps = 0.3f;  // forward speed of the approach
  float approach_gain = 1.0f;       // yaw rate per rad of the goal's bearing from the box, 1/s
  float approach_w_radps = 0.3f;    // largest |yaw rate| of the approach
};

enum class PushMode { kPush, kRecover, kApproach, kFinish };

const char* to_string(PushMode mode);

class ContactSupervisor {
 public:
  explicit ContactSupervisor(const ContactSupervisorOptions& options = {}) : options_(options) {}

  // One control iteration at time t_s (s, increasing) with the measured gap (m) and box-to-goal distance (m).
  PushMode update(double t_s, float gap_m, float goal_distance_m);
  PushMode mode() const { return mode_; }
  // Why the last update chose kFinish or kRecover, for the log ("" otherwise).
  const char* reason() const { return reason_; }
  void reset();
  const ContactSupervisorOptions& options() const { return options_; }

  // The command [v, w] that drives back onto a box whose centre is at (forward, lateral) in the robot frame.
  Eigen::Vector2f recovery_command(float forward_m, float lateral_m, float w_max_radps) const;
  // The approach's command [v, w]: forward, turning towards `goal_from_box` (the goal minus the box centre, in the
  // robot frame: +x ahead, +y to the left).
  Eigen::Vector2f approach_command(const Eigen::Vector2f& goal_from_box) const;

 private:
  ContactSupervisorOptions options_;
  PushMode mode_ = PushMode::kPush;
  const char* reason_ = "";
  double recovery_start_s_ = 0;
  bool approaching_ = false;   // kApproach started: recoveries hand back to it, not to MPPI
  double apart_since_s_ = -1;  // since when the gap has been wider than touch_gap_m; -1 while touching
  double best_time_s_ = -1;   // when the box last came stall_progress_m closer than best_distance_m_
  float best_distance_m_ = 0;
};

}  // namespace pushflow::mppi
