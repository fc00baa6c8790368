#include "rosbag_recorder_node.h"

PUSHFLOW_PLUGIN(pushflow::rosbag_recorder::RosbagRecorderNode,
                "Writes its inputs to a ROS 1 bag (sensor_msgs/Image, CameraInfo, Imu, PoseStamped, Odometry, Twist)")
