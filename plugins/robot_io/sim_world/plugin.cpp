#include "sim_world_node.h"

PUSHFLOW_PLUGIN(pushflow::sim_world::SimWorldNode,
                "Simulated robot, box and camera (MuJoCo + OSMesa): images, poses, episodes; takes cmd_vel")
