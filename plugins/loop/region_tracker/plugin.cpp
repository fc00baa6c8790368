// The plugin entry point of libpushflow_region_tracker.so.
#include "region_tracker_node.h"

PUSHFLOW_PLUGIN(pushflow::region_tracker::RegionTrackerNode,
                "Box pose from the colours around its projected contour: a sparse-viewpoint region tracker (SRT3D), "
                "seeded by the prediction, in place of the CNN and PnP")
