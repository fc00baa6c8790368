#pragma once
// rosbag_source: plays chosen topics of a ROS 1 bag into a graph, one output port per kind of message.
//
//   bag --> [ rosbag_source ] --> image, depth (ImageFrame, with K from camera_info_topic and T_R_C from TF)
//                             --> camera_info (CameraInfo)
//                             --> robot_pose, object_pose, estimate, prediction (Pose: PoseStamped or Odometry)
//                             --> odometry (RobotState: Odometry)   --> cmd_vel (Control: Twist)
//
// A port plays when its `<port>_topic` is set. Every message is emitted at its bag time (the time it was recorded),
// stamped with its header stamp (a Twist, which has none, with its bag time). On the SIM clock the bag plays as fast
// as the graph takes it and always the same way; on the WALL clock at the recorded speed. time_origin moves the bag
// onto the graph clock: `recorded` keeps the stamps (a bag recorded from a graph, whose clock starts at 0),
// `bag_start` starts the graph clock at the bag's first message (a robot's bag, stamped since 1970); `auto` picks
// `recorded` for bags that start within the first day and `bag_start` otherwise.
//
// open() checks the bag before anything plays: a file that is not a bag or is cut short, a topic the bag does not
// have, or a topic of another type are errors that name the bag, the topic, the port and the types.
//
// Example config (replay of a recorded run, see graphs/replay_bag.pbtxt):
//   node { name: "bag" plugin: "rosbag_source"
//          param { key: "bag_path" value: "run.bag" }
//          param { key: "image_topic" value: "/camera/image" }
//          param { key: "camera_info_topic" value: "/camera/camera_info" }
//          param { key: "robot_pose_topic" value: "/mocap/robot/pose" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushflow::rosbag_source {

struct RosbagSourceOptions {
  std::string bag_path;           // the bag to play
  std::string image_topic;        // sensor_msgs/Image -> image; empty = not played
  std::string depth_topic;        // sensor_msgs/Image (16UC1 mm or 32FC1 m) -> depth, CV_32FC1 metres
  std::string camera_info_topic;  // sensor_msgs/CameraInfo -> camera_info, and K of the images
  std::string robot_pose_topic;   // geometry_msgs/PoseStamped or nav_msgs/Odometry -> robot_pose
  std::string object_pose_topic;  // same types -> object_pose
  std::string estimate_topic;     // same types -> estimate
  std::string prediction_topic;   // same types -> prediction
  std::string odometry_topic;     // nav_msgs/Odometry -> odometry (RobotState)
  std::string cmd_vel_topic;      // geometry_msgs/Twist -> cmd_vel
  std::string tf_topic = "/tf_static";  // tf2_msgs/TFMessage holding T_R_C (child: the camera's frame)
  std::vector<double> T_R_C;            // x, y, z, qw, qx, qy, qz; empty = from tf_topic
  std::vector<double> T_M_O;            // the box model in its markers' frame: object_pose = topic pose * T_M_O
  std::string robot_frame = "R";        // child frame of robot_pose from a PoseStamped
  std::string object_frame = "O";       // child frame of object_pose, estimate and prediction from a PoseStamped
  std::string time_origin = "auto";     // auto, recorded or bag_start
};

class RosbagSourceNode : public Node {
 public:
  RosbagSourceNode();
  ~RosbagSourceNode() override;
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  enum class Kind { kImage, kDepth, kCameraInfo, kPose, kOdometry, kTwist };
  struct Stream {
    std::string port;        // output port name (for messages)
    const std::string* topic;
    Kind kind;
    std::string child_frame;  // kPose: the child frame of a PoseStamped
    int output = -1;          // kPose: index into pose_outputs_
    int64_t last_stamp_ns = INT64_MIN;
    uint64_t played = 0, skipped = 0;
  };

  Status check_topics();
  Status load_camera_pose();
  // A rigid-transform parameter (x, y, z, qw, qx, qy, qz) as a pose from `frame` to `child`.
  static Status pose_param(const char* name, const std::vector<double>& v, const std::string& frame,
                           const std::string& child, msg::Pose* pose);
  Status emit_message(ProcessContext& ctx, const rosbag::MessageInstance& m, Stream& stream);
  Stream* stream_of(const std::string& topic);
  std::string describe() const;  // "bag 'path'"

  RosbagSourceOptions options_;
  OutputPort<ImageFrame> image_, depth_;
  OutputPort<msg::CameraInfo> camera_info_;
  std::vector<OutputPort<msg::Pose>> pose_outputs_;  // robot_pose, object_pose, estimate, prediction
  OutputPort<msg::RobotState> odometry_;
  OutputPort<msg::Control> cmd_vel_;

  std::vector<Stream> streams_;
  std::unique_ptr<rosbag::Bag> bag_;
  std::unique_ptr<rosbag::View> view_;
  std::optional<rosbag::View::iterator> next_;
  int64_t origin_ns_ = 0;
  msg::Pose T_R_C_;
  std::optional<Eigen::Isometry3d> T_M_O_;  // applied to object_pose; none = identity
  std::optional<msg::CameraInfo> camera_;  // the latest camera_info (the first one before it is reached)
};

}  // namespace pushflow::rosbag_source
