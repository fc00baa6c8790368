// The plugin entry point of libpushflow_zebrapose.so.
#include "zebrapose_node.h"

PUSHFLOW_PLUGIN(pushflow::zebrapose::ZebraPoseNode,
                "2D-3D correspondences from a ZebraPose-style code CNN (ONNX, OpenCV DNN on the CPU): object mask and "
                "surface code bits over the RoI, decoded with the code book the network was trained on")
