#include "bop_writer_node.h"

PUSHFLOW_PLUGIN(pushflow::bop::BopWriterNode, "Writes rendered frames and ground-truth poses as a BOP dataset")
