#include "ros_subscriber_node.h"

#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>

#include <ros/master.h>
#include <ros/message_traits.h>
#include <ros/subscribe_options.h>
#include <spdlog/spdlog.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pushflow::ros_subscriber {
namespace {

constexpr int64_t kNever = std::numeric_limits<int64_t>::min();
constexpr size_t kCameraInfosKept = 32;

template <class M>
std::string type_of() {
  return ros::message_traits::datatype<M>();
}
template <class M>
std::string md5_of() {
  return ros::message_traits::md5sum<M>();
}

const char* type_name_of(PoseMessage kind) {
  switch (kind) {
    case PoseMessage::kPoseStamped: return "geometry_msgs/PoseStamped";
    case PoseMessage::kOdometry: return "nav_msgs/Odometry";
    case PoseMessage::kTf: return "tf2_msgs/TFMessage";
  }
  return "?";
}
std::string md5_of(PoseMessage kind) {
  switch (kind) {
    case PoseMessage::kPoseStamped: return md5_of<geometry_msgs::PoseStamped>();
    case PoseMessage::kOdometry: return md5_of<nav_msgs::Odometry>();
    case PoseMessage::kTf: return md5_of<tf2_msgs::TFMessage>();
  }
  return "";
}

// The message as M, or null when its type is another (the caller rejects it). Throws on a malformed payload.
template <class M>
boost::shared_ptr<M> as(const topic_tools::ShapeShifter& message) {
  if (message.getDataType() != type_of<M>() || message.getMD5Sum() != md5_of<M>()) return nullptr;
  return message.instantiate<M>();
}

struct Planar {
  double x, y, theta;
};
Planar planar_of(const msg::Pose& pose) {
  return {pose.position().x(), pose.position().y(), yaw_of(quaternion_from_msg(pose.orientation()))};
}

}  // namespace

RosSubscriberNode::RosSubscriberNode() {
  declare_source();
  image_ = declare_output<ImageFrame>(
      "image", "camera image with K (from camera_info) and T_R_C (parameters): CV_8UC3 RGB for rgb8/bgr8/bgra8, "
               "CV_8UC1 mono8, CV_16UC1 16UC1, CV_32FC1 32FC1; stamped with the image's header stamp");
  camera_info_ = declare_output<msg::CameraInfo>("camera_info", "K and T_R_C, at each camera_info message");
  robot_pose_ = declare_output<msg::Pose>("robot_pose", "T_W_R, child frame R, at each robot pose message");
  robot_state_ = declare_output<msg::RobotState>(
      "robot_state", "planar robot state in W: Odometry's twist, or velocities over velocity_window_s of poses");
  object_pose_ = declare_output<msg::Pose>("object_pose", "T_W_O, child frame O, at each object pose message");

  RosSubscriberOptions& o = options_;
  bind_param("master_uri", &o.master_uri, "ROS master, http://HOST:PORT; empty = $ROS_MASTER_URI");
  bind_param("master_timeout_s", &o.master_timeout_s, "open() fails when no master answers within this, s",
             {0.01, 3600});
  bind_param("poll_period_s", &o.poll_period_s, "period of the ticks that emit what arrived, s", {1e-4, 10});
  bind_param("queue_size", &o.queue_size, "roscpp's queue per topic, messages (older ones are dropped by ROS)",
             {1, 10000});
  bind_param("image_topic", &o.image_topic, "sensor_msgs/Image topic; empty = no images");
  bind_param("camera_info_topic", &o.camera_info_topic,
             "sensor_msgs/CameraInfo topic (K of the images); empty = images carry no K");
  bind_param("camera_info_wait_s", &o.camera_info_wait_s,
             "how long an image waits for the camera_info of its own stamp before it takes the latest, s", {0, 10});
  bind_param("camera_position_m", &o.camera_position_m, "T_R_C translation: camera centre in R (x, y, z), m");
  bind_param("camera_rotation_wxyz", &o.camera_rotation_wxyz,
             "T_R_C rotation: camera axes (OpenCV: x right, y down, z forward) in R, quaternion w, x, y, z");
  bind_param("robot_pose_topic", &o.robot_pose_topic, "robot pose topic; empty = no robot pose or state");
  bind_choice("robot_pose_message", &o.robot_pose_message,
              {{"pose_stamped", PoseMessage::kPoseStamped}, {"odometry", PoseMessage::kOdometry},
               {"tf", PoseMessage::kTf}},
              "what the robot pose topic carries: geometry_msgs/PoseStamped, nav_msgs/Odometry or tf2_msgs/TFMessage");
  bind_param("robot_tf_frame", &o.robot_tf_frame, "tf only: the child frame that is the robot");
  bind_param("object_pose_topic", &o.object_pose_topic, "object (box) pose topic; empty = no object pose");
  bind_choice("object_pose_message", &o.object_pose_message,
              {{"pose_stamped", PoseMessage::kPoseStamped}, {"odometry", PoseMessage::kOdometry},
               {"tf", PoseMessage::kTf}},
              "what the object pose topic carries (as robot_pose_message)");
  bind_param("object_tf_frame", &o.object_tf_frame, "tf only: the child frame that is the box");
  bind_param("tf_parent_frame", &o.tf_parent_frame, "tf only: the parent frame of both; empty = any");
  bind_param("world_frame_id", &o.world_frame_id,
             "frame id written on the poses and states (the ROS frame, e.g. OptiTrack's 'world', is W); empty = "
             "the ROS message's");
  bind_param("velocity_window_s", &o.velocity_window_s,
             "robot_state from PoseStamped or tf: velocities are differences over this span, s", {1e-3, 10});
}

RosSubscriberNode::~RosSubscriberNode() = default;

Status RosSubscriberNode::subscribe(Topic* topic, const std::string& type, const std::string& md5sum,
                                    void (RosSubscriberNode::*on_message)(Topic&, const topic_tools::ShapeShifter&)) {
  topic->expected_type = type;
  PF_RETURN_IF_ERROR(check_advertised_type(*topic));
  ros::SubscribeOptions ops;
  // Any type is accepted by roscpp (ShapeShifter), so that a wrong one reaches the node and is counted, instead of
  // roscpp refusing the connection with only a line on its own console.
  ops.template init<topic_tools::ShapeShifter>(
      topic->name, static_cast<uint32_t>(options_.queue_size),
      [this, topic, on_message](const boost::shared_ptr<const topic_tools::ShapeShifter>& m) {
        ++topic->received;
        try {
          (this->*on_message)(*topic, *m);
        } catch (const std::exception& e) {
          reject(*topic, "malformed", std::string("cannot be read: ") + e.what());
        }
      });
  ops.callback_queue = queue_.get();
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  (void)md5sum;
  topic->subscriber = session_->handle().subscribe(ops);
  PF_CHECK(topic->subscriber) << "cannot subscribe to " << topic->name;
  return Status::Ok();
}

Status RosSubscriberNode::check_advertised_type(const Topic& topic) const {
  ros::master::V_TopicInfo advertised;
  if (!ros::master::getTopics(advertised)) return Status::Ok();  // checked again on each message
  for (const auto& t : advertised) {
    if (t.name != ros::names::resolve(topic.name)) continue;
    PF_CHECK(t.datatype == topic.expected_type || t.datatype == "*")
        << topic.output << ": topic " << topic.name << " is advertised as " << t.datatype << ", not "
        << topic.expected_type << " (the " << topic.output << " topic and message parameters name what it must carry)";
  }
  return Status::Ok();
}

Status RosSubscriberNode::open(Context& ctx) {
  const RosSubscriberOptions& o = options_;
  log_ = &ctx.log();
  PF_CHECK(o.camera_position_m.size() == 3) << "camera_position_m needs 3 values (x, y, z), got "
                                            << o.camera_position_m.size();
  PF_CHECK(o.camera_rotation_wxyz.size() == 4) << "camera_rotation_wxyz needs 4 values (w, x, y, z), got "
                                               << o.camera_rotation_wxyz.size();
  T_R_C_ = msg::Pose();
  T_R_C_.mutable_header()->set_frame_id("R");
  T_R_C_.set_child_frame_id("C");
  T_R_C_.mutable_position()->set_x(o.camera_position_m[0]);
  T_R_C_.mutable_position()->set_y(o.camera_position_m[1]);
  T_R_C_.mutable_position()->set_z(o.camera_position_m[2]);
  T_R_C_.mutable_orientation()->set_w(o.camera_rotation_wxyz[0]);
  T_R_C_.mutable_orientation()->set_x(o.camera_rotation_wxyz[1]);
  T_R_C_.mutable_orientation()->set_y(o.camera_rotation_wxyz[2]);
  T_R_C_.mutable_orientation()->set_z(o.camera_rotation_wxyz[3]);
  PF_RETURN_IF_ERROR(check_pose(T_R_C_, "camera_position_m / camera_rotation_wxyz (T_R_C)"));

  ros_bridge::SessionOptions session;
  session.master_uri = o.master_uri;
  session.master_timeout_s = o.master_timeout_s;
  PF_RETURN_IF_ERROR(ros_bridge::RosSession::acquire(session, &session_));
  queue_ = std::make_unique<ros::CallbackQueue>();
  topics_.clear();
  image_topic_ = robot_topic_ = nullptr;
  const auto add = [this](const std::string& output, const std::string& name) {
    topics_.push_back(std::make_unique<Topic>());
    topics_.back()->output = output;
    topics_.back()->name = name;
    return topics_.back().get();
  };
  if (!o.image_topic.empty()) {
    image_topic_ = add("image", o.image_topic);
    PF_RETURN_IF_ERROR(subscribe(image_topic_, type_of<sensor_msgs::Image>(), md5_of<sensor_msgs::Image>(),
                                 &RosSubscriberNode::on_image));
  }
  if (!o.camera_info_topic.empty())
    PF_RETURN_IF_ERROR(subscribe(add("camera_info", o.camera_info_topic), type_of<sensor_msgs::CameraInfo>(),
                                 md5_of<sensor_msgs::CameraInfo>(), &RosSubscriberNode::on_camera_info));
  if (!o.robot_pose_topic.empty()) {
    robot_topic_ = add("robot_pose", o.robot_pose_topic);
    PF_RETURN_IF_ERROR(subscribe(robot_topic_, type_name_of(o.robot_pose_message), md5_of(o.robot_pose_message),
                                 &RosSubscriberNode::on_robot_pose));
  }
  if (!o.object_pose_topic.empty())
    PF_RETURN_IF_ERROR(subscribe(add("object_pose", o.object_pose_topic), type_name_of(o.object_pose_message),
                                 md5_of(o.object_pose_message), &RosSubscriberNode::on_object_pose));
  if (topics_.empty()) ctx.log().warn("no topic set: the node emits nothing");
  images_.clear();
  camera_infos_.clear();
  camera_info_by_stamp_.clear();
  robot_poses_.clear();
  object_poses_.clear();
  robot_states_.clear();
  velocity_history_.clear();
  last_image_ns_ = last_camera_info_ns_ = last_robot_pose_ns_ = last_object_pose_ns_ = last_robot_state_ns_ = kNever;
  for (const auto& t : topics_) ctx.log().info("subscribed to {} ({}) on {}", t->name, t->expected_type,
                                               session_->master_uri());
  return Status::Ok();
}

void RosSubscriberNode::reject(Topic& topic, const std::string& reason, const std::string& detail) {
  ++topic.rejected;
  if (topic.warned[reason]) return;
  topic.warned[reason] = true;
  if (log_)
    log_->error("{}: a message on {} rejected, {} (further '{}' rejections on this topic are counted in the "
                "metric {}_rejected, not logged)",
                topic.output, topic.name, detail, reason, topic.output);
}

bool RosSubscriberNode::to_graph_ns(Topic& topic, int64_t ros_ns, int64_t* graph_ns) {
  *graph_ns = ros_ns - graph_start_ros_ns_;
  if (*graph_ns >= 0) return true;
  reject(topic, "before_start",
         "stamped " + std::to_string(ros_ns) + " ns (ROS time), before the graph started at " +
             std::to_string(graph_start_ros_ns_) + " ns (a stamp of 0 means the publisher did not set it)");
  return false;
}

void RosSubscriberNode::on_image(Topic& topic, const topic_tools::ShapeShifter& message) {
  const auto image = as<sensor_msgs::Image>(message);
  if (!image) return reject(topic, "wrong_type", "it is a " + message.getDataType() + ", not a " + topic.expected_type);
  int64_t stamp_ns = 0;
  if (!to_graph_ns(topic, ros_messages::from_ros_time(image->header.stamp), &stamp_ns)) return;
  PendingImage pending{stamp_ns, ImageFrame(), now_ns_};
  const Status status = ros_messages::from_ros_image(*image, topic.name, &pending.frame);
  if (!status.ok()) return reject(topic, "unreadable", status.message());
  images_.push_back(std::move(pending));
}

void RosSubscriberNode::on_camera_info(Topic& topic, const topic_tools::ShapeShifter& message) {
  const auto info = as<sensor_msgs::CameraInfo>(message);
  if (!info) return reject(topic, "wrong_type", "it is a " + message.getDataType() + ", not a " + topic.expected_type);
  int64_t stamp_ns = 0;
  if (!to_graph_ns(topic, ros_messages::from_ros_time(info->header.stamp), &stamp_ns)) return;
  msg::CameraInfo camera;
  const Status status = ros_messages::from_ros_camera_info(*info, topic.name, &camera);
  if (!status.ok()) return reject(topic, "unreadable", status.message());
  camera.mutable_header()->set_stamp_ns(stamp_ns);
  *camera.mutable_t_r_c() = T_R_C_;
  camera.mutable_t_r_c()->mutable_header()->set_stamp_ns(stamp_ns);
  camera_info_by_stamp_[stamp_ns] = camera;
  while (camera_info_by_stamp_.size() > kCameraInfosKept) camera_info_by_stamp_.erase(camera_info_by_stamp_.begin());
  camera_infos_.push_back({stamp_ns, std::move(camera)});
}

bool RosSubscriberNode::read_pose(Topic& topic, const topic_tools::ShapeShifter& message, PoseMessage kind,
                                  const std::string& tf_frame, const std::string& child_frame_id, msg::Pose* pose,
                                  msg::RobotState* odometry_state, bool* has_state) {
  *has_state = false;
  Status status;
  const auto wrong = [&] {
    reject(topic, "wrong_type", "it is a " + message.getDataType() + ", not a " + topic.expected_type);
    return false;
  };
  switch (kind) {
    case PoseMessage::kPoseStamped: {
      const auto m = as<geometry_msgs::PoseStamped>(message);
      if (!m) return wrong();
      status = ros_messages::from_ros_pose(*m, child_frame_id, topic.name, pose);
      break;
    }
    case PoseMessage::kOdometry: {
      const auto m = as<nav_msgs::Odometry>(message);
      if (!m) return wrong();
      status = ros_messages::from_ros_odometry(*m, topic.name, pose);
      if (status.ok() && odometry_state) {
        status = ros_messages::from_ros_odometry(*m, topic.name, odometry_state);
        *has_state = status.ok();
      }
      break;
    }
    case PoseMessage::kTf: {
      const auto m = as<tf2_msgs::TFMessage>(message);
      if (!m) return wrong();
      bool found = false;
      status = ros_messages::from_ros_tf(*m, tf_frame, options_.tf_parent_frame, topic.name, pose, &found);
      if (status.ok() && !found) return false;  // a TF message carries whichever frames its publisher has
      break;
    }
  }
  if (!status.ok()) {
    reject(topic, "unreadable", status.message());
    return false;
  }
  int64_t stamp_ns = 0;
  if (!to_graph_ns(topic, pose->header().stamp_ns(), &stamp_ns)) return false;
  pose->mutable_header()->set_stamp_ns(stamp_ns);
  pose->set_child_frame_id(child_frame_id);
  if (!options_.world_frame_id.empty()) pose->mutable_header()->set_frame_id(options_.world_frame_id);
  if (*has_state) {
    odometry_state->mutable_header()->set_stamp_ns(stamp_ns);
    odometry_state->mutable_header()->set_frame_id(pose->header().frame_id());
  }
  return true;
}

void RosSubscriberNode::on_robot_pose(Topic& topic, const topic_tools::ShapeShifter& message) {
  msg::Pose pose;
  msg::RobotState state;
  bool has_state = false;
  if (!read_pose(topic, message, options_.robot_pose_message, options_.robot_tf_frame, "R", &pose, &state,
                 &has_state))
    return;
  if (has_state) robot_states_.push_back({pose.header().stamp_ns(), std::move(state)});
  else add_robot_state_from_pose(pose);
  robot_poses_.push_back({pose.header().stamp_ns(), std::move(pose)});
}

void RosSubscriberNode::on_object_pose(Topic& topic, const topic_tools::ShapeShifter& message) {
  msg::Pose pose;
  bool has_state = false;
  if (!read_pose(topic, message, options_.object_pose_message, options_.object_tf_frame, "O", &pose, nullptr,
                 &has_state))
    return;
  object_poses_.push_back({pose.header().stamp_ns(), std::move(pose)});
}

// Velocities of a pose stream: the displacement since the oldest pose within velocity_window_s, v along the
// current heading and w the heading's change, each over the time between the two.
void RosSubscriberNode::add_robot_state_from_pose(const msg::Pose& pose) {
  const int64_t t = pose.header().stamp_ns();
  if (!velocity_history_.empty() && t <= velocity_history_.back().header().stamp_ns()) return;  // counted on emit
  velocity_history_.push_back(pose);
  const int64_t window_ns = static_cast<int64_t>(options_.velocity_window_s * 1e9);
  while (velocity_history_.size() > 2 && t - velocity_history_[1].header().stamp_ns() >= window_ns)
    velocity_history_.pop_front();
  const Planar now = planar_of(pose);
  msg::RobotState state;
  state.mutable_header()->set_stamp_ns(t);
  state.mutable_header()->set_frame_id(pose.header().frame_id());
  state.set_x(now.x);
  state.set_y(now.y);
  state.set_theta(now.theta);
  const msg::Pose& first = velocity_history_.front();
  const double dt = static_cast<double>(t - first.header().stamp_ns()) * 1e-9;
  if (dt > 0) {
    const Planar before = planar_of(first);
    state.set_v(((now.x - before.x) * std::cos(now.theta) + (now.y - before.y) * std::sin(now.theta)) / dt);
    state.set_w(wrap_angle(now.theta - before.theta) / dt);
  }
  robot_states_.push_back({t, std::move(state)});
}

template <class T>
void RosSubscriberNode::emit_in_order(ProcessContext& ctx, OutputPort<T> port, Topic& topic,
                                      std::deque<Stamped<T>>* queue, int64_t* last_ns, bool count_age) {
  for (auto& m : *queue) {
    if (m.stamp_ns < *last_ns) {
      reject(topic, "out_of_order",
             "stamped " + std::to_string(m.stamp_ns) + " ns, older than the last one emitted (" +
                 std::to_string(*last_ns) + " ns)");
      continue;
    }
    *last_ns = m.stamp_ns;
    if (count_age) topic.age_ms.push_back(static_cast<double>(ctx.now_ns() - m.stamp_ns) * 1e-6);
    ctx.emit(port, std::move(m.value), m.stamp_ns);
  }
  queue->clear();
}

// An image leaves with the camera_info of its own stamp; after camera_info_wait_s, or once a later camera_info has
// come, with the latest one. Without a camera_info topic it carries T_R_C only.
void RosSubscriberNode::emit_images(ProcessContext& ctx) {
  const int64_t wait_ns = static_cast<int64_t>(options_.camera_info_wait_s * 1e9);
  const bool have_info_topic = !options_.camera_info_topic.empty();
  while (!images_.empty()) {
    PendingImage& image = images_.front();
    const msg::CameraInfo* camera = nullptr;
    if (have_info_topic) {
      auto exact = camera_info_by_stamp_.find(image.stamp_ns);
      if (exact != camera_info_by_stamp_.end()) {
        camera = &exact->second;
      } else {
        const bool later_came = !camera_info_by_stamp_.empty() &&
                                camera_info_by_stamp_.rbegin()->first > image.stamp_ns;
        if (!later_came && ctx.now_ns() - image.waiting_since_ns < wait_ns) break;  // wait for it
        if (camera_info_by_stamp_.empty()) {
          reject(*image_topic_, "no_camera_info",
                 "no camera_info arrived on " + options_.camera_info_topic + " within camera_info_wait_s");
          images_.pop_front();
          continue;
        }
        camera = &camera_info_by_stamp_.rbegin()->second;
      }
    }
    if (image.stamp_ns < last_image_ns_) {
      reject(*image_topic_, "out_of_order", "stamped " + std::to_string(image.stamp_ns) +
                                                " ns, older than the last image emitted (" +
                                                std::to_string(last_image_ns_) + " ns)");
      images_.pop_front();
      continue;
    }
    if (camera) {
      image.frame.camera = *camera;
    } else {
      image.frame.camera = msg::CameraInfo();
      image.frame.camera.set_width(static_cast<uint32_t>(image.frame.pixels.cols));
      image.frame.camera.set_height(static_cast<uint32_t>(image.frame.pixels.rows));
      *image.frame.camera.mutable_t_r_c() = T_R_C_;
    }
    image.frame.camera.mutable_header()->set_stamp_ns(image.stamp_ns);
    last_image_ns_ = image.stamp_ns;
    image_topic_->age_ms.push_back(static_cast<double>(ctx.now_ns() - image.stamp_ns) * 1e-6);
    ctx.emit(image_, std::move(image.frame), image.stamp_ns);
    images_.pop_front();
  }
}

Status RosSubscriberNode::process(ProcessContext& ctx) {
  now_ns_ = ctx.now_ns();
  graph_start_ros_ns_ = session_->graph_start_ros_ns(now_ns_);
  queue_->callAvailable(ros::WallDuration(0));
  // Poses before images: a frame's consumers interpolate the robot pose at the frame's stamp.
  if (robot_topic_) {
    emit_in_order(ctx, robot_pose_, *robot_topic_, &robot_poses_, &last_robot_pose_ns_);
    emit_in_order(ctx, robot_state_, *robot_topic_, &robot_states_, &last_robot_state_ns_, false);
  }
  for (const auto& t : topics_) {
    if (t->output == "object_pose") emit_in_order(ctx, object_pose_, *t, &object_poses_, &last_object_pose_ns_);
    if (t->output == "camera_info") emit_in_order(ctx, camera_info_, *t, &camera_infos_, &last_camera_info_ns_);
  }
  if (image_topic_) emit_images(ctx);
  ctx.schedule_tick(ctx.now_ns() + std::max<int64_t>(1, static_cast<int64_t>(options_.poll_period_s * 1e9)));
  return Status::Ok();
}

Status RosSubscriberNode::close(Context& ctx) {
  for (const auto& t : topics_) {
    t->subscriber.shutdown();
    ctx.record_metric(t->output + "_received", static_cast<double>(t->received));
    ctx.record_metric(t->output + "_rejected", static_cast<double>(t->rejected));
    if (!t->age_ms.empty()) {
      std::vector<double>& age = t->age_ms;
      std::sort(age.begin(), age.end());
      const auto at = [&](double q) { return age[static_cast<size_t>(q * static_cast<double>(age.size() - 1))]; };
      ctx.record_metric(t->output + "_age_ms_p50", at(0.5));
      ctx.record_metric(t->output + "_age_ms_p99", at(0.99));
      ctx.record_metric(t->output + "_age_ms_max", age.back());
    }
    if (t->rejected > 0)
      ctx.log().warn("{}: {} of {} messages on {} rejected", t->output, t->rejected, t->received, t->name);
  }
  topics_.clear();
  queue_.reset();
  session_.reset();
  log_ = nullptr;
  return Status::Ok();
}

}  // namespace pushflow::ros_subscriber
