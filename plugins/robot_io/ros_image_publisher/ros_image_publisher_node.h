#pragma once
// ros_image_publisher: the graph's camera frames as sensor_msgs/Image and sensor_msgs/CameraInfo, by default on the
// ZED's topics, so that another process (graphs/split_perception.pbtxt: ros_image_source) or any ROS tool sees what
// a ZED on the Husky would publish.
//
//   image (ImageFrame) --> [ ros_image_publisher ] --> /zed/left/image_rect_color (sensor_msgs/Image)
//                                                  --> /zed/left/camera_info (sensor_msgs/CameraInfo, same stamp)
//
// Stamps: the frame's graph stamp plus the ROS time at graph time 0 (ros_bridge/ros_session.h). The encoding is
// the parameter's, or by pixel type: rgb8 for the project's CV_8UC3 RGB, mono8, 16UC1, 32FC1. K goes into
// CameraInfo; T_R_C has no place there (a subscriber takes it from its parameters).
//
// Errors: an unknown encoding or an empty image_topic fails open(); a frame that does not convert (an encoding that
// does not fit its pixels, an empty image) is an error of that firing and is not sent. Metrics at close:
// image_published, camera_info_published.
//
// Example config:
//   node { name: "camera_out" plugin: "ros_image_publisher" input { port: "image" from: "world.image" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <ros_bridge/bridge_node.h>
#include <ros_bridge/publication.h>

#include <string>

namespace pushflow::ros_image_publisher {

struct RosImagePublisherOptions {
  std::string image_topic = "/zed/left/image_rect_color";
  std::string camera_info_topic = "/zed/left/camera_info";  // empty: no CameraInfo
  std::string encoding;                                     // empty: by pixel type
  std::string frame_id = "zed_left_camera_optical_frame";
};

class RosImagePublisherNode : public ros_bridge::BridgeNode {
 public:
  RosImagePublisherNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  RosImagePublisherOptions options_;
  InputPort<ImageFrame> image_;
  ros_bridge::Publication image_out_{"image"}, camera_info_out_{"camera_info"};
};

}  // namespace pushflow::ros_image_publisher
