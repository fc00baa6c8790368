// The plugin entry point of libpushflow_pose_error.so.
#include "pose_error_node.h"

PUSHFLOW_PLUGIN(pushflow::PoseError, "Translational/rotational error of a pose stream against ground truth")
