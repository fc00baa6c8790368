#include "moving_average_node.h"

PUSHFLOW_PLUGIN(example::MovingAverageNode, "Mean of the last `window` values of a msg::Scalar stream")
