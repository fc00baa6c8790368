#pragma once
// The data-collection pushing policy: randomized, piecewise-constant pushes that keep the box on the bumper.
//
// Time is cut into segments of random length (segment_min_s..segment_max_s). Each segment draws one kind:
//   kExplore   forward speed v in [v_min, v_max] and a constant turn rate w in [-w_explore_max, w_explore_max];
//   kStraight  forward speed as above, no turn;
//   kGoal      a goal-directed push: a goal drawn 3..6 m from the box within +-goal_angle_max_rad of the robot's
//              heading; the turn rate steers the robot's heading toward the box-to-goal direction.
// On top of every kind, a contact term turns the robot toward the box (w += k_contact * bearing of the box centre in
// the robot frame): a box sliding off one side of the bumper is caught again, so most steps stay in contact.
// When the bearing exceeds reacquire_bearing_rad the box is about to be lost, and the robot only steers back to it,
// at reacquire_v_mps.
//
// Deterministic: the same seed and the same sequence of states give the same commands.

#include <pushflow/planar_pose.h>

#include <cstdint>
#include <random>

namespace pushflow::push_driver {

struct PushPolicyOptions {
  double v_min_mps = 0.15;
  double v_max_mps = 0.6;
  double w_explore_max_radps = 0.6;
  double segment_min_s = 0.5;
  double segment_max_s = 2.5;
  double p_goal = 0.25;      // probability that a segment is goal-directed
  double p_straight = 0.25;  // probability that a segment drives straight
  double goal_angle_max_rad = 1.0;
  double k_goal = 1.0;       // rad/s per rad of heading error
  double k_contact = 1.0;    // rad/s per rad of box bearing
  double reacquire_bearing_rad = 0.5;
  double reacquire_v_mps = 0.1;
  double w_max_radps = 1.0;  // final clamp of |w|
};

enum class SegmentKind { kExplore, kStraight, kGoal, kReacquire };
const char* to_string(SegmentKind kind);

struct PushCommand {
  double v_mps = 0.0;
  double w_radps = 0.0;
  SegmentKind kind = SegmentKind::kExplore;  // what produced it (kReacquire when the contact guard took over)
};

class PushPolicy {
 public:
  PushPolicy(const PushPolicyOptions& options, uint64_t seed);

  // The command for time t_s given the current states. Draws a new segment when the current one has ended.
  PushCommand step(double t_s, const PlanarPose& robot, const PlanarPose& object);
  // A new episode: the next step() starts a fresh segment.
  void start_episode() { segment_valid_ = false; }

  // Box centre bearing in the robot frame (0 = straight ahead, positive = to the left).
  static double box_bearing_rad(const PlanarPose& robot, const PlanarPose& object);

 private:
  struct Segment {
    SegmentKind kind = SegmentKind::kExplore;
    double v_mps = 0.0;
    double w_radps = 0.0;
    double goal_x = 0.0, goal_y = 0.0;
    double end_s = 0.0;
  };
  void draw_segment(double t_s, const PlanarPose& robot, const PlanarPose& object);
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  PushPolicyOptions options_;
  std::mt19937_64 rng_;
  Segment segment_;
  bool segment_valid_ = false;
};

}  // namespace pushflow::push_driver
