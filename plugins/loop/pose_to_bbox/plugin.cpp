// The plugin entry point of libpushflow_pose_to_bbox.so.
#include "pose_to_bbox_node.h"

PUSHFLOW_PLUGIN(pushflow::pose_to_bbox::PoseToBboxNode,
                "Region of Interest from a predicted object pose: projects the model's 3D bounding box, squares "
                "and pads it, crops and resizes the frame (thesis section 3.2)")
