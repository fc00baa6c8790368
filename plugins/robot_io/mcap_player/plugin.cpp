#include "mcap_player_node.h"

PUSHFLOW_PLUGIN(pushflow::mcap_player::McapPlayerNode, "Plays an MCAP recording of mcap_recorder into a graph")
