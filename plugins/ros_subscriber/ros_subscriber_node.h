#pragma once
// ros_subscriber: ROS 1 topics into a graph, as a source node. The robot's camera, its pose and the box's
// motion-capture pose come from a ROS robot (the thesis' Clearpath Husky with a ZED camera and OptiTrack) or from
// another pushflow process (graphs/split_*.pbtxt).
//
//   /zed/left/image_rect_color (sensor_msgs/Image) --+
//   /zed/left/camera_info (sensor_msgs/CameraInfo) --+--> image (ImageFrame, with K and T_R_C), camera_info
//   /vrpn_client_node/husky/pose (PoseStamped, Odometry or TF) --> robot_pose (W->R), robot_state
//   /vrpn_client_node/box/pose (PoseStamped, Odometry or TF) ----> object_pose (W->O)
//
// A topic parameter left empty subscribes nothing and its outputs stay silent. ROS callbacks run on the node's own
// ros::CallbackQueue; every tick (poll_period_s) the node takes what arrived and emits it, stamped with the ROS
// header stamp mapped to graph time (ros_bridge/ros_session.h: graph_ns = ros_ns - ROS time at graph time 0).
// Use the WALL clock: on the SIM clock graph time does not follow ROS time.
//
// Metrics at close, per subscribed topic: <output>_received, <output>_rejected, and <output>_age_ms_p50 / _p99 /
// _max: how old a message was when the node emitted it (graph time minus its stamp), i.e. the time from the
// sensor's stamp to the graph, transport and the poll period included.
//
// Rejected, counted (metric <output>_rejected) and logged once per topic and reason, never emitted: a message of
// another type than the parameters say (e.g. a Twist on the image topic), one that does not convert (an unknown
// encoding, a quaternion that is not a rotation), one stamped before the graph started, and one older than the last
// emitted on its output. A topic already advertised with another type when the node opens is an error at open.
//
// Example config (the Husky's defaults need no parameter):
//   executor { clock: WALL }
//   node { name: "robot" plugin: "ros_subscriber" }
//   node { name: "prediction_in" plugin: "ros_subscriber"
//          param { key: "image_topic" value: "" } param { key: "robot_pose_topic" value: "" }
//          param { key: "object_pose_topic" value: "/pushflow/prediction" } }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <ros_bridge/ros_session.h>

#include <ros/callback_queue.h>
#include <ros/subscriber.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace topic_tools {
class ShapeShifter;
}

namespace pushflow::ros_subscriber {

// The ROS message a pose topic carries.
enum class PoseMessage { kPoseStamped, kOdometry, kTf };

struct RosSubscriberOptions {
  std::string master_uri;          // empty: $ROS_MASTER_URI
  double master_timeout_s = 5.0;   // open() fails when no master answers within this, s
  double poll_period_s = 0.002;    // ticks that take the arrived messages, s
  int64_t queue_size = 10;         // roscpp's per-topic queue, messages
  std::string image_topic = "/zed/left/image_rect_color";
  std::string camera_info_topic = "/zed/left/camera_info";
  double camera_info_wait_s = 0.1;  // how long an image waits for the camera_info of its stamp, s
  // T_R_C: the camera (OpenCV axes: x right, y down, z forward) in the robot frame R. Default: the simulated
  // Husky's mount (plugins/lib/sim world_config.h: 0.2, 0, 0.75 m, optical axis 30 deg below the horizontal).
  std::vector<double> camera_position_m{0.2, 0.0, 0.75};
  std::vector<double> camera_rotation_wxyz{0.3535533905932738, -0.6123724356957945, 0.6123724356957945,
                                           -0.3535533905932738};
  std::string robot_pose_topic = "/vrpn_client_node/husky/pose";
  PoseMessage robot_pose_message = PoseMessage::kPoseStamped;
  std::string robot_tf_frame = "base_link";  // tf only: the child frame that is the robot
  std::string object_pose_topic = "/vrpn_client_node/box/pose";
  PoseMessage object_pose_message = PoseMessage::kPoseStamped;
  std::string object_tf_frame = "box";  // tf only: the child frame that is the box
  std::string tf_parent_frame;          // tf only: the parent frame both must have; empty = any
  std::string world_frame_id = "W";     // frame id of the poses emitted (ROS's "world", "map", ... is W); empty = ROS's
  double velocity_window_s = 0.05;      // robot_state from poses: velocities over this span, s
};

class RosSubscriberNode : public Node {
 public:
  RosSubscriberNode();
  ~RosSubscriberNode() override;
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // One subscribed topic and what became of its messages.
  struct Topic {
    std::string output;  // the output port it feeds (for metrics and messages)
    std::string name;
    std::string expected_type;
    ros::Subscriber subscriber;
    int64_t received = 0, rejected = 0;
    std::vector<double> age_ms;  // graph time at emission minus the stamp, per message emitted
    std::map<std::string, bool> warned;  // reasons logged once
  };
  template <class T>
  struct Stamped {
    int64_t stamp_ns;
    T value;
  };
  struct PendingImage {
    int64_t stamp_ns;
    ImageFrame frame;
    int64_t waiting_since_ns;  // graph time of the tick that took it
  };

  Status subscribe(Topic* topic, const std::string& type, const std::string& md5sum,
                   void (RosSubscriberNode::*on_message)(Topic&, const topic_tools::ShapeShifter&));
  Status check_advertised_type(const Topic& topic) const;
  void reject(Topic& topic, const std::string& reason, const std::string& detail);
  // Graph time of a ROS stamp; false (and counted) when it is before the graph's start.
  bool to_graph_ns(Topic& topic, int64_t ros_ns, int64_t* graph_ns);

  void on_image(Topic& topic, const topic_tools::ShapeShifter& message);
  void on_camera_info(Topic& topic, const topic_tools::ShapeShifter& message);
  void on_robot_pose(Topic& topic, const topic_tools::ShapeShifter& message);
  void on_object_pose(Topic& topic, const topic_tools::ShapeShifter& message);
  bool read_pose(Topic& topic, const topic_tools::ShapeShifter& message, PoseMessage kind,
                 const std::string& tf_frame, const std::string& child_frame_id, msg::Pose* pose,
                 msg::RobotState* odometry_state, bool* has_state);

  void emit_images(ProcessContext& ctx);
  void add_robot_state_from_pose(const msg::Pose& pose);
  template <class T>
  void emit_in_order(ProcessContext& ctx, OutputPort<T> port, Topic& topic, std::deque<Stamped<T>>* queue,
                     int64_t* last_ns, bool count_age = true);

  RosSubscriberOptions options_;
  OutputPort<ImageFrame> image_;
  OutputPort<msg::CameraInfo> camera_info_;
  OutputPort<msg::Pose> robot_pose_, object_pose_;
  OutputPort<msg::RobotState> robot_state_;

  // Run state (from open()).
  std::shared_ptr<ros_bridge::RosSession> session_;
  std::unique_ptr<ros::CallbackQueue> queue_;
  std::vector<std::unique_ptr<Topic>> topics_;
  Topic* image_topic_ = nullptr;
  Topic* robot_topic_ = nullptr;
  msg::Pose T_R_C_;
  spdlog::logger* log_ = nullptr;
  int64_t graph_start_ros_ns_ = 0;
  int64_t now_ns_ = 0;  // graph time of the current tick
  // Arrived, not yet emitted.
  std::deque<PendingImage> images_;
  std::deque<Stamped<msg::CameraInfo>> camera_infos_;
  std::map<int64_t, msg::CameraInfo> camera_info_by_stamp_;  // the last few, for pairing with images
  std::deque<Stamped<msg::Pose>> robot_poses_, object_poses_;
  std::deque<Stamped<msg::RobotState>> robot_states_;
  std::deque<msg::Pose> velocity_history_;  // robot poses of the last velocity_window_s
  int64_t last_image_ns_, last_camera_info_ns_, last_robot_pose_ns_, last_object_pose_ns_, last_robot_state_ns_;
};

}  // namespace pushflow::ros_subscriber
