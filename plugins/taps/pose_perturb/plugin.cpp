// The plugin entry point of libpushflow_pose_perturb.so.
#include "pose_perturb_node.h"

PUSHFLOW_PLUGIN(pushflow::PosePerturb, "A pose stream with seeded Gaussian position and rotation errors added")
