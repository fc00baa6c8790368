#include "push_policy.h"

#include <algorithm>
#include <cmath>

namespace pushflow::push_driver {

const char* to_string(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kExplore: return "explore";
    case SegmentKind::kStraight: return "straight";
    case SegmentKind::kGoal: return "goal";
    case SegmentKind::kReacquire: return "reacquire";
  }
  return "?";
}

PushPolicy::PushPolicy(const PushPolicyOptions& options, uint64_t seed) : options_(options), rng_(seed) {}

double PushPolicy::box_bearing_rad(const PlanarPose& robot, const PlanarPose& object) {
  const double dx = object.x - robot.x, dy = object.y - robot.y;
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  return std::atan2(-s * dx + c * dy, c * dx + s * dy);
}

void PushPolicy::draw_segment(double t_s, const PlanarPose& robot, const PlanarPose& object) {
  Segment next;
  next.end_s = t_s + uniform(options_.segment_min_s, options_.segment_max_s);
  next.v_mps = uniform(options_.v_min_mps, options_.v_max_mps);
  const double kind = uniform(0.0, 1.0);
  if (kind < options_.p_goal) {
    next.kind = SegmentKind::kGoal;
    const double direction = robot.theta + uniform(-options_.goal_angle_max_rad, options_.goal_angle_max_rad);
    const double distance_m = uniform(3.0, 6.0);
    next.goal_x = object.x + distance_m * std::cos(direction);
    next.goal_y = object.y + distance_m * std::sin(direction);
  } else if (kind < options_.p_goal + options_.p_straight) {
    next.kind = SegmentKind::kStraight;
  } else {
    next.kind = SegmentKind::kExplore;
    next.w_radps = uniform(-options_.w_explore_max_radps, options_.w_explore_max_radps);
  }
  segment_ = next;
  segment_valid_ = true;
}

PushCommand PushPolicy::step(double t_s, const PlanarPose& robot, const PlanarPose& object) {
  if (!segment_valid_ || t_s >= segment_.end_s) draw_segment(t_s, robot, object);

  PushCommand command;
  const double bearing = box_bearing_rad(robot, object);
  if (std::abs(bearing) > options_.reacquire_bearing_rad) {
    command.kind = SegmentKind::kReacquire;
    command.v_mps = options_.reacquire_v_mps;
    command.w_radps = options_.k_contact * bearing;
  } else {
    command.kind = segment_.kind;
    command.v_mps = segment_.v_mps;
    double w = segment_.w_radps;
    if (segment_.kind == SegmentKind::kGoal) {
      const double to_goal = std::atan2(segment_.goal_y - object.y, segment_.goal_x - object.x);
      w = options_.k_goal * wrap_angle(to_goal - robot.theta);
    }
    command.w_radps = w + options_.k_contact * bearing;
  }
  command.w_radps = std::clamp(command.w_radps, -options_.w_max_radps, options_.w_max_radps);
  return command;
}

}  // namespace pushflow::push_driver
