// The plugin entry point of libpushflow_mppi.so.
#include "mppi_node.h"

PUSHFLOW_PLUGIN(pushflow::MppiNode, "MPPI pushing controller with a learned box dynamics ensemble")
