// The plugin entry point of libpushflow_blind_motion.so.
#include "blind_motion_node.h"

PUSHFLOW_PLUGIN(pushflow::blind_motion::BlindMotionNode,
                "Records how long the robot kept moving after its last valid estimate (it must never drive blind)")
