#include "rosbag_source_node.h"

PUSHFLOW_PLUGIN(pushflow::rosbag_source::RosbagSourceNode,
                "Plays chosen topics of a ROS 1 bag into a graph (images, camera info, poses, odometry, commands)")
