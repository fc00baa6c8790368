#include "ros_image_source_node.h"

PUSHFLOW_PLUGIN(pushflow::ros_image_source::RosImageSourceNode,
                "A ROS 1 camera into the graph: sensor_msgs/Image + CameraInfo -> image (with K and T_R_C), "
                "camera_info")
