#include "ros_pose_publisher_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_pose_publisher::RosPosePublisherNode,
                "A pose stream of the graph to ROS as geometry_msgs/PoseStamped, nav_msgs/Odometry or TF")
