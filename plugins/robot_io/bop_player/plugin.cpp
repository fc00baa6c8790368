#include "bop_player_node.h"

PUSHFLOW_PLUGIN(pushflow::bop_player::BopPlayerNode,
                "Plays one split of a BOP dataset: images, camera, camera pose, ground-truth object pose, BOP ids")
