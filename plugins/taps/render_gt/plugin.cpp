#include "render_gt_node.h"

PUSHFLOW_PLUGIN(pushflow::render_gt::RenderGtNode,
                "Depth and the box's visible mask of a recorded frame, rendered from the models at its motion-capture "
                "poses")
