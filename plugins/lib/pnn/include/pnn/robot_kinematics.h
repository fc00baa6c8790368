#pragma once
// The robot side of a rollout: a differential-drive base moves as a unicycle and tracks its command.

#include "pnn/push_features.h"

namespace pushflow::pnn {

// One step of every column: the robot part of `states` (11 x N) moves with the commands (2 x N) for dt_s, heading
// integrated at the midpoint; the state's v, w become the command (the base is assumed to track it).
void step_unicycle(const ControlBatch& controls, float dt_s, StateBatch* states);

}  // namespace pushflow::pnn
