#include "ros_pose_source_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_pose_source::RosPoseSourceNode,
                "One ROS 1 pose topic into the graph (geometry_msgs/PoseStamped, nav_msgs/Odometry or one tf frame), "
                "as a source")
