#include "pose_switch_node.h"

PUSHFLOW_PLUGIN(pushflow::pose_switch::PoseSwitchNode, "Running start: motion capture first, then the vision poses")
