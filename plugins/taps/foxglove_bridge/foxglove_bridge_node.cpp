#include "foxglove_bridge_node.h"

#include "message_schema/message_schema.h"

#include <object_model/triangle_mesh.h>
#include <pushflow/pose_conversions.h>

#include <foxglove/ImageAnnotations.pb.h>
#include <foxglove/SceneUpdate.pb.h>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace pushflow::foxglove_bridge {
namespace {

constexpr Rgba kRoiColour{1.0, 0.85, 0.1, 1.0};
constexpr Rgba kEstimateColour{0.1, 0.8, 0.2, 0.8};
constexpr Rgba kTruthColour{0.9, 0.2, 0.2, 0.4};
constexpr Rgba kTruthOutlineColour{0.9, 0.2, 0.2, 1.0};
constexpr Rgba kPredictionColour{0.2, 0.45, 1.0, 0.5};
constexpr Rgba kRobotColour{0.45, 0.45, 0.5, 0.9};
constexpr Rgba kGoalColour{0.2, 0.65, 0.2, 0.9};
constexpr int64_t kTimePeriodNs = 100'000'000;  // time messages: ten a second of graph time
constexpr double kPathStepM = 0.01;             // a path point every centimetre at most

Channel protobuf_channel(uint32_t id, std::string topic, const google::protobuf::Descriptor& message) {
  return {id, std::move(topic), "protobuf", message.full_name(), "protobuf",
          message_schema::file_descriptor_set(message)};
}

Status size_of(const std::vector<double>& list, const char* param, Eigen::Vector3d* size) {
  PF_CHECK(list.size() == 3 && list[0] > 0 && list[1] > 0 && list[2] > 0)
      << "parameter '" << param << "': three positive lengths x,y,z (m) expected, got " << list.size() << " numbers";
  *size = {list[0], list[1], list[2]};
  return Status::Ok();
}

}  // namespace

FoxgloveBridgeNode::FoxgloveBridgeNode() {
  const InputWiring any = InputWiring::any().optional();
  image_ = declare_input<ImageFrame>("image", "camera frames (CV_8UC3 RGB or CV_8UC1), with K and T_R_C", any);
  roi_ = declare_input<RoiFrame>("roi", "the RoI of a frame (pose_to_bbox), drawn as a square on the image", any);
  estimate_camera_ = declare_input<msg::Pose>(
      "estimate_camera", "estimated T_C_O, drawn on the image as the box's outline (the last frame's K)", any);
  poses_ = {
      {"estimate", declare_input<msg::Pose>("estimate", "estimated T_W_O", any), kEstimateColour, false, false, "O", {}},
      {"truth", declare_input<msg::Pose>("truth", "true T_W_O, also drawn on the frames that carry T_W_C", any),
       kTruthColour, false, true, nullptr, {}},
      {"prediction", declare_input<msg::Pose>("prediction", "predicted T_W_O", any), kPredictionColour, false, false,
       nullptr, {}},
      {"robot_pose", declare_input<msg::Pose>("robot_pose", "T_W_R", any), kRobotColour, true, false, "R", {}}};
  cmd_vel_ = declare_input<msg::Control>("cmd_vel", "commands, plotted on /metrics (cmd_vel.v, cmd_vel.w)", any);
  scalar_ = declare_input<msg::Scalar>("scalar", "any scalar stream (e.g. pnp.status), plotted on /metrics", any);

  bind_param("address", &options_.address,
             "interface to listen on; another than 127.0.0.1 shows the camera and poses to that network, unauthenticated");
  bind_param("port", &options_.port, "TCP port; 0 = a free one (logged at open)", {0, 65535});
  bind_choice("image_format", &options_.image_format, {"jpeg", "raw"},
              "/camera/image as foxglove.CompressedImage (jpeg) or foxglove.RawImage (raw)");
  bind_param("jpeg_quality", &options_.jpeg_quality, "JPEG quality", {1, 100});
  bind_param("client_queue_bytes", &options_.client_queue_bytes,
             "bytes queued for a client before its new messages are dropped", {1024, 1e10});
  bind_param("object_model", &options_.object_model,
             "PLY model of the box (a path or a shared asset): its bounding box is the cubes and outlines drawn");
  bind_param("object_metres_per_unit", &options_.object_metres_per_unit, "PLY units to metres", {1e-6, 1e3});
  bind_param("robot_size_m", &options_.robot_size_m, "robot size x,y,z (m): its cube, standing on R's origin");
  bind_param("goal", &options_.goal, "goal of the box x,y in W (m), drawn on /scene; unset: none", {-1000, 1000});
  bind_param("scene_hz", &options_.scene_hz, "/scene and /tf updates per pose input, at most, Hz", {0.1, 1000});
  bind_param("metrics_hz", &options_.metrics_hz, "/metrics messages per second of graph time", {0.1, 100});
  bind_param("path_points", &options_.path_points, "longest path kept per pose input (points 1 cm apart)",
             {2, 1e6});
}

std::vector<Channel> FoxgloveBridgeNode::channels() const {
  const google::protobuf::Descriptor& image = options_.image_format == "raw" ? *foxglove::RawImage::descriptor()
                                                                             : *foxglove::CompressedImage::descriptor();
  const nlohmann::json number = {{"type", "number"}};
  const nlohmann::json per_input = {{"type", "object"}, {"additionalProperties", number}};
  const nlohmann::json percentiles = {
      {"type", "object"},
      {"additionalProperties", {{"type", "object"}, {"properties", {{"p50", number}, {"p99", number}}}}}};
  const nlohmann::json metrics_schema = {
      {"type", "object"},
      {"properties",
       {{"age_ms", per_input},
        {"rate_hz", per_input},
        {"clients", number},
        {"dropped_messages", number},
        {"cmd_vel", {{"type", "object"}, {"properties", {{"v", number}, {"w", number}}}}},
        {"scalar", number},
        {"compute_ms", percentiles},
        {"latency_ms", percentiles},
        {"figures", per_input}}}};
  std::vector<Channel> list = {
      protobuf_channel(kImage, "/camera/image", image),
      protobuf_channel(kAnnotations, "/camera/annotations", *foxglove::ImageAnnotations::descriptor()),
      protobuf_channel(kScene, "/scene", *foxglove::SceneUpdate::descriptor()),
      protobuf_channel(kTf, "/tf", *foxglove::FrameTransform::descriptor()),
      {kMetrics, "/metrics", "json", "pushflow.LiveMetrics", "jsonschema", metrics_schema.dump()}};
  for (size_t i = 0; i < poses_.size(); ++i)
    list.push_back(protobuf_channel(kPoseChannels + static_cast<uint32_t>(i), std::string("/pushflow/") + poses_[i].name,
                                    *msg::Pose::descriptor()));
  return list;
}

Status FoxgloveBridgeNode::open(Context& ctx) {
  object_model::TriangleMesh model;
  PF_RETURN_IF_ERROR(object_model::read_object_model(options_.object_model, options_.object_metres_per_unit,
                                                     "object_model", &model));
  box_corners_O_ = model.bounding_box_corners_m();
  box_centre_O_ = (model.min_corner_m() + model.max_corner_m()) / 2;
  box_size_m_ = model.max_corner_m() - model.min_corner_m();
  PF_RETURN_IF_ERROR(size_of(options_.robot_size_m, "robot_size_m", &robot_size_m_));
  stats_.clear();
  for (const PortSpec& input : contract().inputs) stats_.push_back({input.name});
  WsServerOptions server;
  server.address = options_.address;
  server.port = options_.port;
  server.client_queue_bytes = static_cast<uint64_t>(options_.client_queue_bytes);
  server.name = "pushflow " + ctx.node_name();
  server_ = std::make_unique<WsServer>(channels(), server);
  Status started = server_->start();
  PF_CHECK(started.ok()) << "parameters 'address', 'port': " << started.message();
  ctx.log().info("foxglove_bridge listening on ws://{}:{}", options_.address, server_->port());
  return Status::Ok();
}

Status FoxgloveBridgeNode::process(ProcessContext& ctx) {
  const int64_t stamp = ctx.stamp_ns();
  int fired = -1;
  Status status;
  if (const ImageFrame* frame = ctx.input(image_)) {
    fired = image_.index();
    status = on_image(*frame, stamp);
  } else if (const RoiFrame* roi = ctx.input(roi_)) {
    fired = roi_.index();
    roi_outline_ = roi_outline(roi->geometry, kRoiColour);
    publish_annotations(stamp);
  } else if (const msg::Pose* T_C_O = ctx.input(estimate_camera_)) {
    fired = estimate_camera_.index();
    box_outline_.reset();
    if (camera_) box_outline_ = box_outline(*T_C_O, box_corners_O_, *camera_, stamp, kEstimateColour);
    publish_annotations(stamp);
  } else if (const msg::Control* cmd = ctx.input(cmd_vel_)) {
    fired = cmd_vel_.index();
    cmd_vel_value_ = *cmd;
  } else if (const msg::Scalar* scalar = ctx.input(scalar_)) {
    fired = scalar_.index();
    scalar_value_ = scalar->value();
  } else {
    for (PoseStream& stream : poses_)
      if (const msg::Pose* pose = ctx.input(stream.port)) {
        fired = stream.port.index();
        on_pose(stream, *pose, stamp);
        break;
      }
  }
  if (fired >= 0) {
    InputStats& s = stats_[static_cast<size_t>(fired)];
    s.seen = true;
    s.age_ms = static_cast<double>(ctx.now_ns() - stamp) * 1e-6;
    ++s.count;
  }
  const int64_t now = ctx.now_ns();
  if (last_time_ns_ == INT64_MIN || now - last_time_ns_ >= kTimePeriodNs) {
    last_time_ns_ = now;
    server_->send_time(static_cast<uint64_t>(std::max<int64_t>(now, 0)));
  }
  if (last_metrics_ns_ == INT64_MIN) last_metrics_ns_ = now;
  if (static_cast<double>(now - last_metrics_ns_) >= 1e9 / options_.metrics_hz) publish_metrics(ctx, now);
  return status;
}

Status FoxgloveBridgeNode::on_image(const ImageFrame& frame, int64_t stamp_ns) {
  camera::PinholeCamera camera;
  if (camera_from_msg(frame.camera, &camera).ok()) camera_ = camera;
  // The true box on this frame: its last pose seen through the frame's camera pose (frames that carry T_W_C).
  Eigen::Isometry3d T_W_C;
  truth_outline_.reset();
  if (camera_ && T_W_O_truth_ && camera_pose_from_msg(frame.camera, &T_W_C).ok()) {
    truth_outline_ = box_outline(pose_to_msg(T_W_C.inverse() * *T_W_O_truth_, stamp_ns, "C", "O"), box_corners_O_,
                                 *camera_, stamp_ns, kTruthOutlineColour);
    publish_annotations(stamp_ns);
  }
  if (frame.camera.has_t_r_c()) publish(kTf, stamp_ns, frame_transform("R", "C", frame.camera.t_r_c(), stamp_ns));
  if (!server_->subscribed(kImage)) return Status::Ok();  // no client sees it: nothing to encode
  if (options_.image_format == "raw") {
    foxglove::RawImage image;
    PF_RETURN_IF_ERROR(raw_image(frame, stamp_ns, &image));
    publish(kImage, stamp_ns, image);
  } else {
    foxglove::CompressedImage image;
    PF_RETURN_IF_ERROR(jpeg_image(frame, options_.jpeg_quality, stamp_ns, &image));
    publish(kImage, stamp_ns, image);
  }
  return Status::Ok();
}

void FoxgloveBridgeNode::on_pose(PoseStream& stream, const msg::Pose& pose, int64_t stamp_ns) {
  const size_t index = static_cast<size_t>(&stream - poses_.data());
  if (stream.is_truth) T_W_O_truth_ = pose_from_msg(pose);
  publish(kPoseChannels + static_cast<uint32_t>(index), stamp_ns, pose);
  const Eigen::Vector3d p(pose.position().x(), pose.position().y(), pose.position().z());
  if (p.allFinite() && (stream.path.empty() || (p - stream.path.back()).norm() >= kPathStepM)) {
    stream.path.push_back(p);
    while (stream.path.size() > static_cast<size_t>(options_.path_points)) stream.path.pop_front();
  }
  if (stream.last_scene_ns != INT64_MIN && static_cast<double>(stamp_ns - stream.last_scene_ns) < 1e9 / options_.scene_hz)
    return;
  stream.last_scene_ns = stamp_ns;
  if (stream.tf_child) publish(kTf, stamp_ns, frame_transform("W", stream.tf_child, pose, stamp_ns));
  if (!server_->subscribed(kScene)) return;
  const std::string name = stream.name;
  foxglove::SceneUpdate update;
  const Eigen::Vector3d& size = stream.is_robot ? robot_size_m_ : box_size_m_;
  const Eigen::Vector3d centre = stream.is_robot ? Eigen::Vector3d(0, 0, size.z() / 2) : box_centre_O_;
  *update.add_entities() = cube_entity(name, "W", pose, size, centre, stream.colour, stamp_ns);
  *update.add_entities() = path_entity(name + "_path", "W", stream.path, stream.colour, stamp_ns);
  if (stream.is_robot && options_.goal) {
    msg::Pose goal;
    goal.mutable_position()->set_x(options_.goal->x());
    goal.mutable_position()->set_y(options_.goal->y());
    goal.mutable_orientation()->set_w(1);
    *update.add_entities() = cube_entity("goal", "W", goal, {0.2, 0.2, 0.02}, {0, 0, 0.01}, kGoalColour, stamp_ns);
  }
  publish(kScene, stamp_ns, update);
}

void FoxgloveBridgeNode::publish_annotations(int64_t stamp_ns) {
  if (!server_->subscribed(kAnnotations)) return;
  foxglove::ImageAnnotations annotations;
  for (const auto& outline : {roi_outline_, truth_outline_, box_outline_})
    if (outline) *annotations.add_points() = *outline;
  publish(kAnnotations, stamp_ns, annotations);
}

void FoxgloveBridgeNode::publish_metrics(const Context& ctx, int64_t now_ns) {
  const double period_s = static_cast<double>(now_ns - last_metrics_ns_) * 1e-9;
  last_metrics_ns_ = now_ns;
  for (InputStats& s : stats_) {
    s.rate_hz = static_cast<double>(s.count) / period_s;
    s.count = 0;
  }
  if (!server_->subscribed(kMetrics)) return;
  const WsServerStats server = server_->stats();
  nlohmann::json metrics = {{"clients", server.clients}, {"dropped_messages", server.messages_dropped}};
  for (const InputStats& s : stats_) {
    if (!s.seen) continue;
    metrics["age_ms"][s.name] = s.age_ms;
    metrics["rate_hz"][s.name] = s.rate_hz;
  }
  if (cmd_vel_value_) metrics["cmd_vel"] = {{"v", cmd_vel_value_->v()}, {"w", cmd_vel_value_->w()}};
  if (scalar_value_) metrics["scalar"] = *scalar_value_;
  // The graph's own figures: each node's compute time, the profiler's latency pairs, what the nodes recorded.
  const GraphFigures graph = ctx.graph_figures();
  for (const GraphFigures::NodeFigures& n : graph.nodes)
    if (n.compute_p99_ms > 0) metrics["compute_ms"][n.name] = {{"p50", n.compute_p50_ms}, {"p99", n.compute_p99_ms}};
  for (const GraphFigures::LatencyFigures& l : graph.latencies)
    if (l.count) metrics["latency_ms"][l.from + " -> " + l.to] = {{"p50", l.p50_ms}, {"p99", l.p99_ms}};
  for (const auto& [name, value] : graph.metrics) metrics["figures"][name] = value;
  server_->publish(kMetrics, static_cast<uint64_t>(std::max<int64_t>(now_ns, 0)),
                   std::make_shared<const std::string>(metrics.dump()));
}

void FoxgloveBridgeNode::publish(uint32_t channel, int64_t stamp_ns, const google::protobuf::Message& message) {
  if (!server_->subscribed(channel)) return;
  server_->publish(channel, static_cast<uint64_t>(std::max<int64_t>(stamp_ns, 0)),
                   std::make_shared<const std::string>(message.SerializeAsString()));
}

Status FoxgloveBridgeNode::close(Context& ctx) {
  const WsServerStats stats = server_->stats();
  server_->stop();
  ctx.record_metric("live_dropped_messages", static_cast<double>(stats.messages_dropped));
  ctx.record_metric("live_clients_max", stats.clients_max);
  ctx.record_metric("live_messages_sent", static_cast<double>(stats.messages_sent));
  ctx.log().info("foxglove_bridge: {} messages sent, {} dropped for slow clients, {} clients at most",
                 stats.messages_sent, stats.messages_dropped, stats.clients_max);
  return Status::Ok();
}

}  // namespace pushflow::foxglove_bridge
