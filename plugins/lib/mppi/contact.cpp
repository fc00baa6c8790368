#include "mppi/contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushflow::mppi {
namespace {

float point_segment_distance(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  const Eigen::Vector2f ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12f), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm();
}

}  // namespace

float bumper_gap_m(const ContactGeometry& g, float forward_m, float lateral_m, float relative_yaw_rad) {
  const float c = std::cos(relative_yaw_rad), s = std::sin(relative_yaw_rad);
  const Eigen::Vector2f centre(forward_m, lateral_m);
  const Eigen::Vector2f ax(c * g.box_half_size_m.x(), s * g.box_half_size_m.x());
  const Eigen::Vector2f ay(-s * g.box_half_size_m.y(), c * g.box_half_size_m.y());
  const Eigen::Vector2f corners[4] = {centre + ax + ay, centre - ax + ay, centre - ax - ay, centre + ax - ay};
  const Eigen::Vector2f left(g.bumper_x_m, g.bumper_half_width_m), right(g.bumper_x_m, -g.bumper_half_width_m);
  // A corner behind the bumper line, within its width: the box overlaps the bumper by that much.
  float deepest = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector2f& p : corners)
    if (std::abs(p.y()) <= g.bumper_half_width_m) deepest = std::min(deepest, p.x() - g.bumper_x_m);
  if (deepest < 0) return deepest;
  float gap = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2f& a = corners[i];
    const Eigen::Vector2f& b = corners[(i + 1) % 4];
    gap = std::min({gap, point_segment_distance(a, left, right), point_segment_distance(left, a, b),
                    point_segment_distance(right, a, b)});
  }
  return gap;
}

ContactMeasurement measure_contact(const ContactGeometry& geometry, const Eigen::Vector3f& robot_W,
                                   const Eigen::Vector3f& box_W, const Eigen::Vector2f& goal_W) {
  const float c = std::cos(robot_W.z()), s = std::sin(robot_W.z());
  // A world vector in the robot frame. The fused multiply-adds are written out: left to the compiler, their
  // rounding depends on how it contracts and vectorises the code around them, and the supervisor's decisions (a gap
  // at a threshold) would change with it. These are the ones the controller has always used.
  const auto in_robot_frame = [c, s](float dx, float dy) {
    return Eigen::Vector2f(std::fma(c, dx, s * dy), std::fma(-s, dx, c * dy));
  };
  ContactMeasurement m;
  const Eigen::Vector2f box_R = in_robot_frame(box_W.x() - robot_W.x(), box_W.y() - robot_W.y());
  m.forward_m = box_R.x();
  m.lateral_m = box_R.y();
  m.relative_yaw_rad = box_W.z() - robot_W.z();
  m.gap_m = bumper_gap_m(geometry, m.forward_m, m.lateral_m, m.relative_yaw_rad);
  const Eigen::Vector2f box_xy(box_W.x(), box_W.y());
  m.goal_distance_m = (box_xy - goal_W).norm();
  const Eigen::Vector2f goal_from_box = goal_W - box_xy;
  m.goal_from_box_R = in_robot_frame(goal_from_box.x(), goal_from_box.y());
  return m;
}

const char* to_string(PushMode mode) {
  switch (mode) {
    case PushMode::kPush: return "push";
    case PushMode::kRecover: return "recover";
    case PushMode::kApproach: return "approach";
    case PushMode::kFinish: return "finish";
  }
  return "?";
}

void ContactSupervisor::reset() {
  mode_ = PushMode::kPush;
  reason_ = "";
  approaching_ = false;
  apart_since_s_ = -1;
  best_time_s_ = -1;
  best_distance_m_ = 0;
}

PushMode ContactSupervisor::update(double t_s, float gap_m, float goal_distance_m) {
  if (mode_ == PushMode::kFinish) return mode_;
  const ContactSupervisorOptions& o = options_;
  reason_ = "";
  if (best_time_s_ < 0 || goal_distance_m <= best_distance_m_ - o.stall_progress_m) {
    best_time_s_ = t_s;
    best_distance_m_ = goal_distance_m;
  }
  if (!(gap_m > o.touch_gap_m)) {
    apart_since_s_ = -1;
  } else if (apart_since_s_ < 0) {
    apart_since_s_ = t_s;
  }
  const bool wide = gap_m > o.separation_gap_m;
  const bool apart_too_long = o.separation_s > 0 && apart_since_s_ >= 0 && t_s - apart_since_s_ >= o.separation_s;
  const bool open = wide || apart_too_long;
  const bool inside = goal_distance_m <= o.finish_radius_m;
  if (inside && open) {
    reason_ = wide ? "a gap opened at the bumper inside the finish radius"
                   : "the bumper has been off the box for separation_s inside the finish radius";
    return mode_ = PushMode::kFinish;
  }
  const bool stalled = t_s - best_time_s_ >= o.stall_s;
  if (inside && stalled) {
    reason_ = "no progress towards the goal inside the finish radius";
    return mode_ = PushMode::kFinish;
  }
  if (inside && approaching_) {
    reason_ = "the approach brought the box inside the finish radius";
    return mode_ = PushMode::kFinish;
  }
  if (mode_ == PushMode::kRecover) {
    if (gap_m <= o.rejoin_gap_m || t_s - recovery_start_s_ >= o.recovery_max_s) {
      mode_ = approaching_ ? PushMode::kApproach : PushMode::kPush;
    }
    return mode_;
  }
  if (!approaching_ && stalled && goal_distance_m <= o.approach_radius_m) {
    reason_ = "no progress towards the goal outside the finish radius";
    approaching_ = true;
    mode_ = PushMode::kApproach;
  }
  if (open) {
    reason_ = wide ? "a gap opened at the bumper" : "the bumper has been off the box for separation_s";
    recovery_start_s_ = t_s;
    return mode_ = PushMode::kRecover;
  }
  return mode_ = approaching_ ? PushMode::kApproach : PushMode::kPush;
}

Eigen::Vector2f ContactSupervisor::recovery_command(float forward_m, float lateral_m, float w_max_radps) const {
  const float bearing = std::atan2(lateral_m, std::max(forward_m, 1e-3f));
  const float v = options_.recovery_speed_mps * std::max(0.0f, std::cos(bearing));
  const float w = std::clamp(options_.recovery_gain * bearing, -w_max_radps, w_max_radps);
  return {v, w};
}

Eigen::Vector2f ContactSupervisor::approach_command(const Eigen::Vector2f& goal_from_box) const {
  const float bearing = std::atan2(goal_from_box.y(), goal_from_box.x());
  const float w = std::clamp(options_.approach_gain * bearing, -options_.approach_w_radps, options_.approach_w_radps);
  return {options_.approach_speed_mps, w};
}

}  // namespace pushflow::mppi
