// The plugin entry point of libpushflow_pose_overlay.so.
#include "pose_overlay_node.h"

PUSHFLOW_PLUGIN(pushflow::pose_overlay::PoseOverlayNode,
                "Camera frames with the vision pipeline drawn on them (RoI, estimated and true box wireframes, "
                "axes, legend, error caption), saved as PNG")
