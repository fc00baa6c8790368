#include "push_driver_node.h"

PUSHFLOW_PLUGIN(pushflow::push_driver::PushDriverNode, "Randomized in-contact pushes for data collection (not MPPI)")
