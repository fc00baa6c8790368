#include "ros_odometry_source_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_odometry_source::RosOdometrySourceNode,
                "A ROS 1 base's wheel odometry (nav_msgs/Odometry) and gyro (sensor_msgs/Imu, optional) into the "
                "graph, as a source")
