#include "ros_subscriber_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_subscriber::RosSubscriberNode,
                "ROS 1 topics into the graph: camera image + camera_info, robot and box poses (PoseStamped, "
                "Odometry or TF), as a source")
