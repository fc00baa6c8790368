// The plugin entry point of libpushflow_pose_accuracy.so.
#include "pose_accuracy_node.h"

PUSHFLOW_PLUGIN(pushflow::PoseAccuracy, "ADD, AUC of ADD and BOP recall of pose estimates; BOP results CSV")
