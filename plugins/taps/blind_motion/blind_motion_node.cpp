#include "blind_motion_node.h"

#include <algorithm>
#include <cmath>

namespace pushflow::blind_motion {

BlindMotionNode::BlindMotionNode() {
  robot_state_ = declare_input<msg::RobotState>("robot_state", "the robot's true state in W; drives the node");
  estimate_ = declare_input<msg::PushState>("estimate", "the states the controller acts on; ready ones are valid",
                                            InputWiring::latest_before().optional());
  bind_param("moving_speed_mps", &options_.moving_speed_mps, "the robot moves when |v| exceeds this, m/s", {0, 10});
  bind_param("moving_rate_radps", &options_.moving_rate_radps, "... or when |w| exceeds this, rad/s", {0, 10});
}

Status BlindMotionNode::open(Context&) {
  first_sample_ns_.reset();
  last_valid_ns_.reset();
  last_sample_ns_.reset();
  blind_motion_max_ns_ = gap_max_ns_ = moving_samples_ = 0;
  return Status::Ok();
}

Status BlindMotionNode::process(ProcessContext& ctx) {
  const msg::RobotState& robot = *ctx.input(robot_state_);
  const int64_t t = ctx.stamp_ns();
  if (!first_sample_ns_) first_sample_ns_ = t;
  last_sample_ns_ = t;
  const msg::PushState* estimate = ctx.input(estimate_);
  if (estimate && estimate->ready()) {
    const int64_t stamp = *ctx.input_stamp_ns(estimate_);
    if (last_valid_ns_ && stamp > *last_valid_ns_) gap_max_ns_ = std::max(gap_max_ns_, stamp - *last_valid_ns_);
    if (!last_valid_ns_ || stamp > *last_valid_ns_) last_valid_ns_ = stamp;
  }
  const int64_t blind_ns = t - last_valid_ns_.value_or(*first_sample_ns_);
  const bool moving = !(std::abs(robot.v()) <= options_.moving_speed_mps) ||
                      !(std::abs(robot.w()) <= options_.moving_rate_radps);  // NaN counts as moving
  if (moving) {
    ++moving_samples_;
    blind_motion_max_ns_ = std::max(blind_motion_max_ns_, blind_ns);
  }
  return Status::Ok();
}

Status BlindMotionNode::close(Context& ctx) {
  if (!first_sample_ns_) return Status::Ok();
  const int64_t open_gap = *last_sample_ns_ - last_valid_ns_.value_or(*first_sample_ns_);
  ctx.record_metric("blind_motion_max_s", 1e-9 * static_cast<double>(blind_motion_max_ns_));
  ctx.record_metric("estimate_gap_max_s", 1e-9 * static_cast<double>(std::max(gap_max_ns_, open_gap)));
  ctx.record_metric("moving_samples", static_cast<double>(moving_samples_));
  ctx.log().info("longest motion after the last valid estimate {:.3f} s; longest gap between valid estimates {:.3f} "
                 "s; {} samples moving",
                 1e-9 * static_cast<double>(blind_motion_max_ns_), 1e-9 * static_cast<double>(std::max(gap_max_ns_, open_gap)),
                 moving_samples_);
  return Status::Ok();
}

}  // namespace pushflow::blind_motion
