#include "ros_cmd_vel_publisher_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_cmd_vel_publisher::RosCmdVelPublisherNode,
                "The graph's commands (Control) to a ROS robot as geometry_msgs/Twist, by default the Husky's cmd_vel")
