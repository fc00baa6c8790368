#include "start_region_node.h"

PUSHFLOW_PLUGIN(pushflow::start_region::StartRegionNode,
                "MoCap-free start: the box on the bumper until the first prediction")
