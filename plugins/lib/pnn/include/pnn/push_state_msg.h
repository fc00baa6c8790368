#pragma once
// Turning a msg::PushState into the model's state column, refusing states no controller should act on.

#include "pnn/push_features.h"

#include <pushflow/pushflow.h>

namespace pushflow::pnn {

// Plausibility limits of a pushing state; a state outside them is a sensing or estimation failure.
struct StateLimits {
  double max_abs_position_m = 1000.0;        // |x|, |y| of robot and box in W
  double max_robot_speed_mps = 10.0;         // |v|
  double max_robot_yaw_rate_radps = 20.0;    // |w|
  double max_object_speed_mps = 10.0;        // |(vx, vy)|
  double max_object_yaw_rate_radps = 50.0;   // |omega|
  double max_robot_object_distance_m = 3.0;  // farther apart than this, nobody is pushing anything
};

// Ok with `state` filled (W frame, PushState order), or an error naming the first bad field and its value. The ready
// flag is not checked here.
Status state_from_msg(const msg::PushState& msg, const StateLimits& limits, Eigen::Matrix<float, kStateDim, 1>* state);

}  // namespace pushflow::pnn
