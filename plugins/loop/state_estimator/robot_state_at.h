#pragma once
// The robot part of the pushing state at the object measurement's time. The robot stream runs at 120 Hz and the
// LATEST_BEFORE input gives the sample at or before the measurement, up to one period (8.3 ms) older; at pushing
// speeds that is millimetres, so the sample is moved forward along its own unicycle motion to line the two up.

#include <pushflow/messages.pb.h>

#include <cstdint>

namespace pushflow::estimator {

// `robot`, sampled at sample_stamp_ns, advanced to stamp_ns at its own (v, w) when it is older by at most
// max_extrapolation_s; otherwise (newer, or too old to extrapolate trustworthily) returned unchanged. The header
// stamp becomes stamp_ns only when the state was advanced.
msg::RobotState robot_state_at(const msg::RobotState& robot, int64_t sample_stamp_ns, int64_t stamp_ns,
                               double max_extrapolation_s);

// True when every number of the robot state is finite.
bool is_finite(const msg::RobotState& robot);

}  // namespace pushflow::estimator
