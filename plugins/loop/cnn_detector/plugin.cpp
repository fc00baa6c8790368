// The plugin entry point of libpushflow_cnn_detector.so.
#include "cnn_detector_node.h"

PUSHFLOW_PLUGIN(pushflow::cnn_detector::CnnDetectorNode,
                "Region of Interest from a learned full-frame 2D detector (CenterNet-style heatmap, ONNX, OpenCV DNN "
                "on the CPU): the thesis' detector baseline, a drop-in for pose_to_bbox")
