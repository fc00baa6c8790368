#include "scalar_relay_node.h"

PUSHFLOW_PLUGIN(pushflow::scalar_relay::ScalarRelayNode, "Passes a msg::Scalar stream through, times a gain")
