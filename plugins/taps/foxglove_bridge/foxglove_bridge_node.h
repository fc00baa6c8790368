#pragma once
// foxglove_bridge: a live view of a running graph in Foxglove. The node is a Foxglove WebSocket server
// (subprotocol foxglove.websocket.v1, ws_server.h) that turns its inputs into Foxglove's message schemas:
//
//   image (ImageFrame)            --> /camera/image        foxglove.CompressedImage (JPEG) or RawImage; T_R_C on /tf
//   roi (RoiFrame)                --> /camera/annotations  foxglove.ImageAnnotations: the RoI square
//   estimate_camera (Pose T_C_O)  --> /camera/annotations  ... and the estimated box's outline (the last frame's K)
//   truth (Pose T_W_O)            --> /camera/annotations  ... and the true box's outline (frames with T_W_C)
//   estimate, truth, prediction (Pose T_W_O), robot_pose (Pose T_W_R)
//                                 --> /scene   foxglove.SceneUpdate: a cube each and its path (and the goal)
//                                 --> /tf      foxglove.FrameTransform W->O (estimate), W->R (robot_pose)
//                                 --> /pushflow/<input>  the pose itself, pushflow.msg.Pose
//   cmd_vel (Control), scalar (Scalar), every input's age and rate, and the graph's figures (each node's compute
//   time, the profiler's latency pairs, what the nodes record: Context::graph_figures)  --> /metrics  JSON, for a Plot
//   panel
//
// Every input is ANY and optional: each packet fires the node on its own, so streams of any rates share one node.
// process() only converts, and only what a client subscribes to (no JPEG encoding without an image subscriber);
// the server thread does the sending. A slow client never holds the graph back: its messages are dropped once its
// send queue holds client_queue_bytes (counted; metrics live_dropped_messages and live_clients_max at close).
// Scene and transform updates of a pose stream go out at scene_hz at most; /pushflow/<input> carries every pose.
//
// The server listens on address:port from open() to close(); port 0 takes a free port. open() logs the URL as
// "foxglove_bridge listening on ws://ADDRESS:PORT". There is no authentication: anyone who reaches the port sees
// the camera and the poses, hence the default 127.0.0.1.
//
// Example config (see graphs/demo_live.pbtxt):
//   node { name: "live" plugin: "foxglove_bridge"
//          input { port: "image" from: "world.image" } input { port: "robot_pose" from: "world.robot_pose" }
//          input { port: "estimate" from: "pnp.object_pose" } }

#include "foxglove_messages.h"
#include "ws_server.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushflow::foxglove_bridge {

struct FoxgloveBridgeOptions {
  std::string address = "127.0.0.1";  // interface to listen on; 0.0.0.0 exposes the view to the whole network
  int port = 8765;                     // 0: a free port, logged at open
  std::string image_format = "jpeg";   // jpeg (foxglove.CompressedImage) or raw (foxglove.RawImage)
  int jpeg_quality = 80;
  int64_t client_queue_bytes = 1 << 20;                      // per client, before its new messages are dropped
  std::string object_model = "obj_000001.ply";                // the box's model: its cubes and outlines
  double object_metres_per_unit = 0.001;
  std::vector<double> robot_size_m = {0.99, 0.67, 0.39};      // the robot's cube
  std::optional<Eigen::Vector2d> goal;                        // drawn on /scene when set
  double scene_hz = 30;     // /scene and /tf updates per pose stream, at most
  double metrics_hz = 10;   // /metrics messages per second of graph time
  int path_points = 2000;   // the longest path kept per pose stream (points 1 cm apart at least)
};

class FoxgloveBridgeNode : public Node {
 public:
  FoxgloveBridgeNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The channels, in advertised order (their ids).
  enum ChannelId : uint32_t { kImage, kAnnotations, kScene, kTf, kMetrics, kPoseChannels };
  // The pose inputs: a cube and a path on /scene each, the pose itself on /pushflow/<name>.
  struct PoseStream {
    const char* name;
    InputPort<msg::Pose> port;
    Rgba colour;
    bool is_robot;         // a robot's cube (robot_size_m, standing on the frame's origin) and the goal with it
    bool is_truth;         // drawn on the camera frames too
    const char* tf_child;  // the frame published on /tf as W -> tf_child, or null
    std::deque<Eigen::Vector3d> path;
    int64_t last_scene_ns = INT64_MIN;
  };
  // What /metrics says of one input.
  struct InputStats {
    std::string name;
    bool seen = false;        // a packet came: the input is reported
    double age_ms = 0;        // graph clock minus the stamp, at arrival, of the last packet
    uint64_t count = 0;       // packets since the last metrics message
    double rate_hz = 0;
  };

  std::vector<Channel> channels() const;
  void publish(uint32_t channel, int64_t stamp_ns, const google::protobuf::Message& message);
  Status on_image(const ImageFrame& frame, int64_t stamp_ns);
  void on_pose(PoseStream& stream, const msg::Pose& pose, int64_t stamp_ns);
  void publish_annotations(int64_t stamp_ns);
  void publish_metrics(const Context& ctx, int64_t now_ns);

  FoxgloveBridgeOptions options_;
  InputPort<ImageFrame> image_;
  InputPort<RoiFrame> roi_;
  InputPort<msg::Pose> estimate_camera_;
  InputPort<msg::Control> cmd_vel_;
  InputPort<msg::Scalar> scalar_;
  std::vector<PoseStream> poses_;

  std::unique_ptr<WsServer> server_;
  std::array<Eigen::Vector3d, 8> box_corners_O_;  // the model's bounding box
  Eigen::Vector3d box_centre_O_, box_size_m_, robot_size_m_;
  std::optional<camera::PinholeCamera> camera_;  // the last frame's, for the box outline
  std::optional<foxglove::PointsAnnotation> roi_outline_, truth_outline_, box_outline_;
  std::optional<Eigen::Isometry3d> T_W_O_truth_;  // the last true box pose, drawn on the frames
  std::vector<InputStats> stats_;  // [input index]
  std::optional<msg::Control> cmd_vel_value_;
  std::optional<double> scalar_value_;
  int64_t last_metrics_ns_ = INT64_MIN, last_time_ns_ = INT64_MIN;
};

}  // namespace pushflow::foxglove_bridge
