// The plugin entry point of libpushflow_pnp.so.
#include "pnp_node.h"

PUSHFLOW_PLUGIN(pushflow::pnp::PnpNode,
                "Object pose from 2D-3D correspondences: RANSAC with P3P hypotheses and LM refinement, in the camera "
                "and the world frame")
