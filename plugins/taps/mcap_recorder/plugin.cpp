#include "mcap_recorder_node.h"

PUSHFLOW_PLUGIN(pushflow::mcap_recorder::McapRecorderNode, "Writes graph streams into an MCAP file (protobuf, chunked, zstd or lz4)")
