#pragma once
// The bag and topics of the tools that read a robot's recording of camera and motion capture (pushflow-calibrate,
// pushflow-bag-to-bop), named as rosbag_source names them, with the checks they share.
//
//   RecordingFlags r;
//   add_recording_flags(&app, &r, "the camera mount: x,y,z (m),qw,qx,qy,qz (default: the bag's TF, --tf-topic)");
//   ...parse...
//   ros_messages::BagReader bag(r.bag);
//   Eigen::Isometry3d T_R_C;
//   if (Status s = open_recording(bag, r, &T_R_C); !s.ok()) exit 2 with s.message();

#include <pose_text.h>
#include <pushflow/pose_conversions.h>
#include <ros_messages/bag_reader.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include <string>

namespace pushflow::tool_cli {

struct RecordingFlags {
  std::string bag, image_topic, camera_info_topic, robot_pose_topic, object_pose_topic;
  std::string tf_topic = "/tf_static";
  std::string T_R_C_text;  // empty: the bag's TF
};

// --bag, the four topics (required), --T-R-C (documented by `T_R_C_doc`) and --tf-topic.
inline void add_recording_flags(CLI::App* app, RecordingFlags* r, const std::string& T_R_C_doc) {
  app->add_option("--bag", r->bag, "the ROS 1 bag")->option_text("B")->required();
  app->add_option("--image-topic", r->image_topic, "sensor_msgs/Image")->option_text("T")->required();
  app->add_option("--camera-info-topic", r->camera_info_topic, "sensor_msgs/CameraInfo (K)")
      ->option_text("T")
      ->required();
  app->add_option("--robot-pose-topic", r->robot_pose_topic, "T_W_R: geometry_msgs/PoseStamped or nav_msgs/Odometry")
      ->option_text("T")->required();
  app->add_option("--object-pose-topic", r->object_pose_topic, "the box's markers, T_W_M: PoseStamped or Odometry")
      ->option_text("T")->required();
  app->add_option("--T-R-C", r->T_R_C_text, T_R_C_doc)->option_text("POSE");
  app->add_option("--tf-topic", r->tf_topic, "tf2_msgs/TFMessage with T_R_C when --T-R-C is not given (default "
                  "/tf_static)")->option_text("T");
}

// Opens the bag, checks each topic's presence and type, and sets *T_R_C from --T-R-C (already validated by the
// caller) or the bag's TF. The first error names the bag, the topic and the flag.
inline Status open_recording(ros_messages::BagReader& bag, const RecordingFlags& r, Eigen::Isometry3d* T_R_C) {
  const std::vector<std::string>& pose_types = ros_messages::BagReader::kPoseTypes;
  PF_RETURN_IF_ERROR(bag.open());
  PF_RETURN_IF_ERROR(bag.check(r.image_topic, "--image-topic", {"sensor_msgs/Image"}));
  PF_RETURN_IF_ERROR(bag.check(r.camera_info_topic, "--camera-info-topic", {"sensor_msgs/CameraInfo"}));
  PF_RETURN_IF_ERROR(bag.check(r.robot_pose_topic, "--robot-pose-topic", pose_types));
  PF_RETURN_IF_ERROR(bag.check(r.object_pose_topic, "--object-pose-topic", pose_types));
  if (std::string error; !r.T_R_C_text.empty()) {
    PF_CHECK(parse_pose_text(r.T_R_C_text, T_R_C, &error)) << "--T-R-C " << error;
    return Status::Ok();
  }
  msg::Pose mount;
  PF_RETURN_IF_ERROR(bag.camera_mount(r.camera_info_topic, r.tf_topic, "--T-R-C", &mount));
  return pose_from_msg(mount, bag.describe() + ": the camera mount on '" + r.tf_topic + "'", T_R_C);
}

}  // namespace pushflow::tool_cli
