#include "scalar_source_node.h"

PUSHFLOW_PLUGIN(pushflow::scalar_source::ScalarSourceNode,
                "Emits a counter (msg::Scalar) at a rate: benchmark and test traffic")
