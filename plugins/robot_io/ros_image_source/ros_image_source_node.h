#pragma once
// ros_image_source: a ROS 1 camera into the graph, as a source node. By default the ZED's left rectified image on the
// thesis' Husky (or another pushflow process's ros_image_publisher, graphs/split_perception.pbtxt).
//
//   /zed/left/camera_info (sensor_msgs/CameraInfo) --> camera_info (CameraInfo: K, T_R_C)
//   /zed/left/image_rect_color (sensor_msgs/Image) --> image (ImageFrame: pixels, K of the latest camera_info, T_R_C)
//
// One datum per fact: a frame carries its camera. K is the latest camera_info received before the image (a camera's
// intrinsics do not change while it runs); T_R_C, the camera's mount on the robot, is a parameter. Each packet is
// stamped with its message's header stamp in graph time (ros_bridge/ros_session.h: graph = ROS - ROS time at graph
// time 0). Use the WALL clock.
//
// Rejected (counted in <output>_rejected, logged once per topic and reason, not emitted): an image before any
// camera_info, an image whose size is not its camera_info's, a message of another type, one that does not convert
// (an unknown encoding, a calibration with distortion) and one stamped before the graph started. Timestamp order
// is the executor's: it drops a packet older than the last on its port and counts it.
//
// Example config:
//   executor { clock: WALL }
//   node { name: "camera" plugin: "ros_image_source" }   # the ZED's topics

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <ros_bridge/source_node.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::ros_image_source {

struct RosImageSourceOptions {
  std::string image_topic = "/zed/left/image_rect_color";
  std::string camera_info_topic = "/zed/left/camera_info";
  // T_R_C: the camera (OpenCV axes: x right, y down, z forward) in the robot frame R. Default: the simulated
  // Husky's mount (plugins/lib/sim world_config.h: 0.2, 0, 0.75 m, optical axis 30 deg below the horizontal).
  std::vector<double> camera_position_m{0.2, 0.0, 0.75};
  std::vector<double> camera_rotation_wxyz{0.3535533905932738, -0.6123724356957945, 0.6123724356957945,
                                           -0.3535533905932738};
};

class RosImageSourceNode : public ros_bridge::SourceNode {
 public:
  RosImageSourceNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  void on_camera_info(const topic_tools::ShapeShifter& message);
  void on_image(const topic_tools::ShapeShifter& message);

  RosImageSourceOptions options_;
  OutputPort<ImageFrame> image_;
  OutputPort<msg::CameraInfo> camera_info_;

  // Run state (from open()).
  msg::Pose T_R_C_;
  ros_bridge::Subscription image_topic_, camera_info_topic_;
  std::optional<msg::CameraInfo> latest_camera_;
  // Arrived since the last tick, with their graph stamps.
  std::vector<std::pair<int64_t, msg::CameraInfo>> camera_infos_;
  std::vector<std::pair<int64_t, ImageFrame>> images_;
};

}  // namespace pushflow::ros_image_source
