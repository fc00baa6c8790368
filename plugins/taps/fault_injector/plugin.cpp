// The plugin entry point of libpushflow_fault_injector.so.
#include "fault_injector_node.h"

PUSHFLOW_PLUGIN(pushflow::fault_injector::FaultInjectorNode,
                "Breaks one edge's stream: drops, bursts, delays, duplicates, reordering, backwards stamps, "
                "corrupted images and poses; seeded, every fault counted")
