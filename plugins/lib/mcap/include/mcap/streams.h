#pragma once
// The streams of a pushflow recording. Each is one port, named alike on mcap_recorder (an input) and mcap_player
// (an output), with its topic in the file by default (the `<port>_topic` parameter of either node moves it). Every
// stream is written as the protobuf message its port type records as (message_schema.h), so a replay emits what was
// recorded, bit for bit.

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

namespace pushflow::mcap {

template <class T>
struct Stream {
  const char* port;
  const char* topic;
  const char* doc;
};

// Calls visit(Stream<T>{...}) for each stream, in this order.
template <class Visit>
void for_each_stream(Visit& visit) {
  visit(Stream<ImageFrame>{"image", "/camera/image", "camera frames, with their camera (K, T_R_C, T_W_C)"});
  visit(Stream<ImageFrame>{"depth", "/camera/depth", "depth frames"});
  visit(Stream<RoiFrame>{"roi", "/roi", "the RoI: where it lies in the frame, and its crop"});
  visit(Stream<msg::CameraInfo>{"camera_info", "/camera/camera_info", "a camera's intrinsics and mount"});
  visit(Stream<msg::Pose>{"robot_pose", "/robot/pose", "T_W_R"});
  visit(Stream<msg::Pose>{"object_pose", "/object/pose", "T_W_O, the true or motion-capture box"});
  visit(Stream<msg::Pose>{"estimate", "/estimate/object_pose", "T_W_O, the estimated box"});
  visit(Stream<msg::Pose>{"estimate_camera", "/estimate/object_pose_camera", "T_C_O, the estimated box"});
  visit(Stream<msg::Pose>{"prediction", "/prediction/object_pose", "T_W_O, the predicted box"});
  visit(Stream<msg::RobotState>{"robot_state", "/robot/state", "the planar robot state"});
  visit(Stream<msg::ObjectState>{"object_state", "/object/state", "the planar box state"});
  visit(Stream<msg::PushState>{"push_state", "/push/state", "the estimator's state of the push"});
  visit(Stream<msg::Odometry>{"odometry", "/odom", "a base's odometry"});
  visit(Stream<msg::Imu>{"imu", "/imu/data", "a gyro's readings"});
  visit(Stream<msg::Control>{"cmd_vel", "/cmd_vel", "the commands"});
  visit(Stream<msg::Correspondences>{"correspondences", "/correspondences", "the CNN's 2D-3D pairs"});
  visit(Stream<msg::Scalar>{"confidence", "/confidence", "a confidence or any other scalar"});
  visit(Stream<msg::EpisodeEvent>{"event", "/episode/event", "episode events"});
}

}  // namespace pushflow::mcap
