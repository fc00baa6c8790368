// The plugin entry point of libpushflow_render_codes.so.
#include "render_codes_node.h"

PUSHFLOW_PLUGIN(pushflow::render_codes::RenderCodesNode,
                "ABLATION: 2D-3D correspondences from ground-truth ZebraPose code maps (ray cast from the true "
                "object pose, optional bit-flip noise and mask erosion); an upper bound, not an estimator")
