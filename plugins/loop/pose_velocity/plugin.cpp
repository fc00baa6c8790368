#include "pose_velocity_node.h"

PUSHFLOW_PLUGIN(pushflow::pose_velocity::PoseVelocityNode,
                "A robot's planar state (x, y, theta, v, w) from its pose stream, velocities by finite differences")
