#include "foxglove_bridge_node.h"

PUSHFLOW_PLUGIN(pushflow::foxglove_bridge::FoxgloveBridgeNode,
                "A live view in Foxglove: serves the camera, annotations, the 3D scene, transforms and metrics over "
                "the Foxglove WebSocket protocol")
