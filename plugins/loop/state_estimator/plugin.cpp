// The plugin entry point of libpushflow_state_estimator.so.
#include "state_estimator_node.h"

PUSHFLOW_PLUGIN(pushflow::estimator::StateEstimatorNode,
                "Object state (pose and velocities) from pose measurements, with a KF or UKF, outlier gate and "
                "warm-up; joined with the robot state into the 11-D pushing state")
