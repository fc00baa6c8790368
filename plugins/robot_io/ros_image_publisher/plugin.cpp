#include "ros_image_publisher_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_image_publisher::RosImagePublisherNode,
                "The graph's camera frames to ROS as sensor_msgs/Image + CameraInfo (by default the ZED's topics)")
