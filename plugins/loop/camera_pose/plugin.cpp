#include "camera_pose_node.h"

PUSHFLOW_PLUGIN(pushflow::camera_pose::CameraPoseNode,
                "Stamps the camera's world pose T_W_C into each frame from a robot pose stream")
