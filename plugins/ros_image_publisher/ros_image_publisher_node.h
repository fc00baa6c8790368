#pragma once
// ros_image_publisher: the graph's camera frames as sensor_msgs/Image and sensor_msgs/CameraInfo, by default on the
// ZED's topics, so that another process (graphs/split_perception.pbtxt) or any ROS tool sees what a ZED on the
// Husky would publish.
//
//   image (ImageFrame) --> [ ros_image_publisher ] --> /zed/left/image_rect_color (sensor_msgs/Image)
//                                                  --> /zed/left/camera_info (sensor_msgs/CameraInfo, same stamp)
//
// Stamps: the frame's graph stamp plus the ROS time at graph time 0 (ros_bridge/ros_session.h). The encoding is
// the parameter's, or by pixel type: rgb8 for the project's CV_8UC3 RGB, mono8, 16UC1, 32FC1. K goes into
// CameraInfo; T_R_C has no place there (a subscriber takes it from its parameters).
//
// Example config:
//   node { name: "camera_out" plugin: "ros_image_publisher" input { port: "image" from: "world.image" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <ros_bridge/ros_session.h>

#include <ros/publisher.h>

#include <memory>
#include <string>

namespace pushflow::ros_image_publisher {

struct RosImagePublisherOptions {
  ros_bridge::SessionOptions session;  // master_uri, master_timeout_s
  std::string image_topic = "/zed/left/image_rect_color";
  std::string camera_info_topic = "/zed/left/camera_info";  // empty: no CameraInfo
  std::string encoding;                                     // empty: by pixel type
  std::string frame_id = "zed_left_camera_optical_frame";
};

class RosImagePublisherNode : public Node {
 public:
  RosImagePublisherNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  RosImagePublisherOptions options_;
  InputPort<ImageFrame> image_;
  std::shared_ptr<ros_bridge::RosSession> session_;
  ros::Publisher image_publisher_, camera_info_publisher_;
  int64_t published_ = 0;
};

}  // namespace pushflow::ros_image_publisher
