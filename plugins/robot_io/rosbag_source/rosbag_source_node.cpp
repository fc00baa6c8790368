#include "rosbag_source_node.h"

#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>

#include <filesystem>
#include <map>
#include <sstream>

namespace pushflow::rosbag_source {
namespace {

constexpr int64_t kOneDayNs = int64_t{86'400} * 1'000'000'000;
constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCameraInfoType = "sensor_msgs/CameraInfo";
constexpr const char* kPoseStampedType = "geometry_msgs/PoseStamped";
constexpr const char* kOdometryType = "nav_msgs/Odometry";
constexpr const char* kTwistType = "geometry_msgs/Twist";
constexpr const char* kTfType = "tf2_msgs/TFMessage";

std::vector<std::string> accepted_types(int kind) {
  switch (kind) {
    case 0: case 1: return {kImageType};
    case 2: return {kCameraInfoType};
    case 3: return {kPoseStampedType, kOdometryType};
    case 4: return {kOdometryType};
    default: return {kTwistType};
  }
}

}  // namespace

RosbagSourceNode::RosbagSourceNode() {
  declare_source();
  image_ = declare_output<ImageFrame>("image", "CV_8UC3 RGB (rgb8, bgr8, bgra8) or CV_8UC1 (mono8), with K and T_R_C");
  depth_ = declare_output<ImageFrame>("depth", "CV_32FC1 metres along z_C (16UC1 millimetres converted), with K and T_R_C");
  camera_info_ = declare_output<msg::CameraInfo>("camera_info", "K from CameraInfo, T_R_C from tf_topic or T_R_C");
  pose_outputs_.push_back(declare_output<msg::Pose>("robot_pose", "T_W_R (motion capture or odometry)"));
  pose_outputs_.push_back(declare_output<msg::Pose>("object_pose", "T_W_O (motion capture)"));
  pose_outputs_.push_back(declare_output<msg::Pose>("estimate", "an estimated object pose"));
  pose_outputs_.push_back(declare_output<msg::Pose>("prediction", "a predicted object pose (stamped with the time it is valid at)"));
  odometry_ = declare_output<msg::RobotState>("odometry", "planar robot state: pose and twist of a nav_msgs/Odometry");
  cmd_vel_ = declare_output<msg::Control>("cmd_vel", "v = linear.x, w = angular.z of a geometry_msgs/Twist");
  bind_required_param("bag_path", &options_.bag_path, "the ROS 1 bag to play");
  bind_param("image_topic", &options_.image_topic, "sensor_msgs/Image topic played on image; empty = none");
  bind_param("depth_topic", &options_.depth_topic, "sensor_msgs/Image topic (16UC1 or 32FC1) played on depth; empty = none");
  bind_param("camera_info_topic", &options_.camera_info_topic,
             "sensor_msgs/CameraInfo topic played on camera_info, K of image and depth (needed by them); empty = none");
  bind_param("robot_pose_topic", &options_.robot_pose_topic,
             "geometry_msgs/PoseStamped or nav_msgs/Odometry topic played on robot_pose; empty = none");
  bind_param("object_pose_topic", &options_.object_pose_topic, "the same, played on object_pose; empty = none");
  bind_param("estimate_topic", &options_.estimate_topic, "the same, played on estimate; empty = none");
  bind_param("prediction_topic", &options_.prediction_topic, "the same, played on prediction; empty = none");
  bind_param("odometry_topic", &options_.odometry_topic, "nav_msgs/Odometry topic played on odometry; empty = none");
  bind_param("cmd_vel_topic", &options_.cmd_vel_topic, "geometry_msgs/Twist topic played on cmd_vel; empty = none");
  bind_param("tf_topic", &options_.tf_topic,
             "tf2_msgs/TFMessage topic with T_R_C (child frame: the camera_info's frame), read when T_R_C is empty");
  bind_param("T_R_C", &options_.T_R_C, "camera in the robot frame: x, y, z (m), qw, qx, qy, qz; empty = from tf_topic");
  bind_param("T_M_O", &options_.T_M_O,
             "the box model frame in the frame object_pose_topic's poses name (its motion-capture markers): "
             "object_pose is that pose times T_M_O; x, y, z (m), qw, qx, qy, qz; empty = identity");
  bind_param("robot_frame", &options_.robot_frame, "child frame of robot_pose read from a PoseStamped");
  bind_param("object_frame", &options_.object_frame, "child frame of object_pose, estimate and prediction from a PoseStamped");
  bind_choice("time_origin", &options_.time_origin, {"auto", "recorded", "bag_start"},
              "graph time of the bag's stamps: recorded (as they are), bag_start (minus the bag's start), auto "
              "(recorded when the bag starts within the first day)");
}

RosbagSourceNode::~RosbagSourceNode() = default;

std::string RosbagSourceNode::describe() const { return "bag '" + options_.bag_path + "'"; }

RosbagSourceNode::Stream* RosbagSourceNode::stream_of(const std::string& topic) {
  for (Stream& s : streams_)
    if (*s.topic == topic) return &s;
  return nullptr;
}

Status RosbagSourceNode::open(Context& ctx) {
  streams_.clear();
  camera_.reset();
  next_.reset();
  view_.reset();
  T_M_O_.reset();
  if (!options_.T_M_O.empty()) {
    msg::Pose T_M_O;
    PF_RETURN_IF_ERROR(pose_param("T_M_O", options_.T_M_O, "M", options_.object_frame, &T_M_O));
    T_M_O_ = pose_from_msg(T_M_O);
  }
  const std::string& path = options_.bag_path;
  std::error_code ec;
  PF_CHECK(std::filesystem::is_regular_file(path, ec)) << describe() << " does not exist (or is not a file)";
  bag_ = std::make_unique<rosbag::Bag>();
  try {
    bag_->open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    bag_.reset();
    return StatusBuilder() << describe() << " cannot be read, it is not a ROS 1 bag or it is cut short: " << e.what();
  }
  // Port, topic, kind, child frame, pose output; in port order.
  const struct {
    const char* port;
    const std::string* topic;
    Kind kind;
    const std::string* child;
    int output;
  } table[] = {{"image", &options_.image_topic, Kind::kImage, nullptr, -1},
               {"depth", &options_.depth_topic, Kind::kDepth, nullptr, -1},
               {"camera_info", &options_.camera_info_topic, Kind::kCameraInfo, nullptr, -1},
               {"robot_pose", &options_.robot_pose_topic, Kind::kPose, &options_.robot_frame, 0},
               {"object_pose", &options_.object_pose_topic, Kind::kPose, &options_.object_frame, 1},
               {"estimate", &options_.estimate_topic, Kind::kPose, &options_.object_frame, 2},
               {"prediction", &options_.prediction_topic, Kind::kPose, &options_.object_frame, 3},
               {"odometry", &options_.odometry_topic, Kind::kOdometry, nullptr, -1},
               {"cmd_vel", &options_.cmd_vel_topic, Kind::kTwist, nullptr, -1}};
  for (const auto& row : table) {
    if (row.topic->empty()) continue;
    for (const Stream& s : streams_)
      PF_CHECK(*s.topic != *row.topic) << describe() << ": topic '" << *row.topic << "' is set for both " << s.port
                                       << " and " << row.port << "; play it on one port";
    Stream s;
    s.port = row.port;
    s.topic = row.topic;
    s.kind = row.kind;
    s.child_frame = row.child ? *row.child : "";
    s.output = row.output;
    streams_.push_back(std::move(s));
  }
  PF_CHECK(!streams_.empty()) << describe() << ": no topic to play; set at least one <port>_topic parameter";
  PF_RETURN_IF_ERROR(check_topics());
  const bool images = !options_.image_topic.empty() || !options_.depth_topic.empty();
  PF_CHECK(!images || !options_.camera_info_topic.empty())
      << describe() << ": image and depth need camera_info_topic (their K); set it to a sensor_msgs/CameraInfo topic";
  if (!options_.camera_info_topic.empty()) PF_RETURN_IF_ERROR(load_camera_pose());

  std::vector<std::string> topics;
  for (const Stream& s : streams_) topics.push_back(*s.topic);
  try {
    view_ = std::make_unique<rosbag::View>(*bag_, rosbag::TopicQuery(topics));
    const int64_t begin_ns = ros_messages::from_ros_time(view_->getBeginTime());
    const bool bag_start = options_.time_origin == "bag_start" || (options_.time_origin == "auto" && begin_ns >= kOneDayNs);
    origin_ns_ = bag_start ? begin_ns : 0;
    next_ = view_->begin();
    ctx.log().info("{}: playing {} messages of {} topics from {:.3f} s to {:.3f} s (bag time){}", describe(),
                   view_->size(), streams_.size(), static_cast<double>(begin_ns) * 1e-9,
                   static_cast<double>(ros_messages::from_ros_time(view_->getEndTime())) * 1e-9,
                   bag_start ? ", the graph clock starting at the first" : "");
  } catch (const std::exception& e) {
    return StatusBuilder() << describe() << " cannot be read: " << e.what();
  }
  return Status::Ok();
}

Status RosbagSourceNode::check_topics() {
  const std::map<std::string, std::string> types = ros_messages::bag_topic_types(*bag_);
  for (const Stream& s : streams_) {
    PF_RETURN_IF_ERROR(ros_messages::check_bag_topic(types, describe(), *s.topic, "output " + s.port,
                                                     accepted_types(static_cast<int>(s.kind))));
  }
  return Status::Ok();
}

Status RosbagSourceNode::pose_param(const char* name, const std::vector<double>& v, const std::string& frame,
                                    const std::string& child, msg::Pose* pose) {
  PF_CHECK(v.size() == 7) << "parameter " << name << " needs 7 numbers (x, y, z, qw, qx, qy, qz), it has " << v.size();
  msg::Pose p;
  p.mutable_header()->set_frame_id(frame);
  p.set_child_frame_id(child);
  p.mutable_position()->set_x(v[0]);
  p.mutable_position()->set_y(v[1]);
  p.mutable_position()->set_z(v[2]);
  p.mutable_orientation()->set_w(v[3]);
  p.mutable_orientation()->set_x(v[4]);
  p.mutable_orientation()->set_y(v[5]);
  p.mutable_orientation()->set_z(v[6]);
  PF_RETURN_IF_ERROR(check_pose(p, std::string("parameter ") + name));
  *pose = p;
  return Status::Ok();
}

// K of the images before the first camera_info is reached (the first one), and T_R_C, which CameraInfo lacks.
Status RosbagSourceNode::load_camera_pose() {
  const std::string& info_topic = options_.camera_info_topic;
  try {
    rosbag::View infos(*bag_, rosbag::TopicQuery(info_topic));
    for (const rosbag::MessageInstance& m : infos) {
      const auto info = m.instantiate<sensor_msgs::CameraInfo>();
      PF_CHECK(info) << describe() << ": topic '" << info_topic << "' does not hold " << kCameraInfoType;
      msg::CameraInfo camera;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_camera_info(*info, describe() + " topic '" + info_topic + "'", &camera));
      camera_ = camera;
      break;
    }
    PF_CHECK(camera_) << describe() << ": topic '" << info_topic << "' has no messages";
    const std::string camera_frame = camera_->header().frame_id();
    if (!options_.T_R_C.empty())
      return pose_param("T_R_C", options_.T_R_C, options_.robot_frame, camera_frame, &T_R_C_);
    const std::string& tf_topic = options_.tf_topic;
    rosbag::View all(*bag_);
    std::string tf_type;
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      if (c->topic == tf_topic) tf_type = c->datatype;
    PF_CHECK(!tf_type.empty()) << describe() << " has no topic '" << tf_topic << "' to read the camera pose T_R_C (frame '"
                               << camera_frame << "') from; set tf_topic, or T_R_C";
    PF_CHECK(tf_type == kTfType) << describe() << ": topic '" << tf_topic << "' (tf_topic) is " << tf_type
                                 << ", expected " << kTfType;
    rosbag::View tfs(*bag_, rosbag::TopicQuery(tf_topic));
    for (const rosbag::MessageInstance& m : tfs) {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      if (!tf) continue;
      bool found = false;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_tf(*tf, camera_frame, options_.robot_frame,
                                                   describe() + " topic '" + tf_topic + "'", &T_R_C_, &found));
      if (found) return Status::Ok();
    }
    return StatusBuilder() << describe() << ": topic '" << tf_topic << "' has no transform from '"
                           << options_.robot_frame << "' to the camera frame '" << camera_frame
                           << "' (T_R_C); set T_R_C, or robot_frame to the camera's parent frame";
  } catch (const std::exception& e) {
    return StatusBuilder() << describe() << " cannot be read: " << e.what();
  }
}

Status RosbagSourceNode::process(ProcessContext& ctx) {
  if (!next_) return Status::Ok();
  rosbag::View::iterator& it = *next_;
  const rosbag::View::iterator end = view_->end();
  try {
    while (it != end) {
      const int64_t play_ns = ros_messages::from_ros_time(it->getTime()) - origin_ns_;
      if (play_ns > ctx.now_ns()) {
        ctx.schedule_tick(play_ns);
        return Status::Ok();
      }
      const rosbag::MessageInstance m = *it;
      ++it;
      Stream* stream = stream_of(m.getTopic());
      if (!stream) continue;
      if (Status s = emit_message(ctx, m, *stream); !s.ok()) {
        // The message is reported and skipped; the bag plays on.
        if (it != end) ctx.schedule_tick(ros_messages::from_ros_time(it->getTime()) - origin_ns_);
        return s;
      }
    }
  } catch (const std::exception& e) {
    next_.reset();
    return StatusBuilder() << describe() << " cannot be read past " << static_cast<double>(ctx.now_ns()) * 1e-9
                           << " s (graph time): " << e.what();
  }
  for (const Stream& s : streams_)
    ctx.log().info("{}: {} played {} messages of '{}'{}", describe(), s.port, s.played, *s.topic,
                   s.skipped ? fmt::format(", skipped {} stamped before the one before them", s.skipped) : "");
  next_.reset();
  return Status::Ok();
}

Status RosbagSourceNode::emit_message(ProcessContext& ctx, const rosbag::MessageInstance& m, Stream& s) {
  const std::string what = describe() + " topic '" + *s.topic + "'";
  const int64_t bag_ns = ros_messages::from_ros_time(m.getTime()) - origin_ns_;
  // The stamp it is emitted with; a stream's stamps may not decrease, so a message stamped before the last is skipped.
  auto admit = [&](int64_t header_ns) -> std::optional<int64_t> {
    const int64_t stamp = header_ns - origin_ns_;
    if (stamp < s.last_stamp_ns || stamp < 0) {
      if (s.skipped++ == 0)
        ctx.log().warn("{}: a message stamped {} ns follows one stamped {} ns; skipping such messages", what, stamp,
                       s.last_stamp_ns);
      return std::nullopt;
    }
    s.last_stamp_ns = stamp;
    ++s.played;
    return stamp;
  };
  switch (s.kind) {
    case Kind::kImage:
    case Kind::kDepth: {
      const auto image = m.instantiate<sensor_msgs::Image>();
      PF_CHECK(image) << what << " does not hold " << kImageType;
      ImageFrame frame;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_image(*image, what, &frame));
      if (s.kind == Kind::kDepth) PF_RETURN_IF_ERROR(ros_messages::depth_in_metres(frame.pixels, what, &frame.pixels));
      PF_CHECK(frame.pixels.cols == static_cast<int>(camera_->width()) &&
               frame.pixels.rows == static_cast<int>(camera_->height()))
          << what << ": image is " << frame.pixels.cols << " x " << frame.pixels.rows << ", its camera_info says "
          << camera_->width() << " x " << camera_->height();
      const auto stamp = admit(ros_messages::from_ros_time(image->header.stamp));
      if (!stamp) return Status::Ok();
      frame.camera = *camera_;
      frame.camera.mutable_header()->set_stamp_ns(*stamp);
      frame.camera.mutable_t_r_c()->mutable_header()->set_stamp_ns(*stamp);
      ctx.emit(s.kind == Kind::kImage ? image_ : depth_, std::move(frame), *stamp);
      return Status::Ok();
    }
    case Kind::kCameraInfo: {
      const auto info = m.instantiate<sensor_msgs::CameraInfo>();
      PF_CHECK(info) << what << " does not hold " << kCameraInfoType;
      msg::CameraInfo camera;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_camera_info(*info, what, &camera));
      const auto stamp = admit(camera.header().stamp_ns());
      if (!stamp) return Status::Ok();
      *camera.mutable_t_r_c() = T_R_C_;
      camera.mutable_t_r_c()->mutable_header()->set_stamp_ns(*stamp);
      camera_ = camera;
      ctx.emit(camera_info_, std::move(camera), *stamp);
      return Status::Ok();
    }
    case Kind::kPose: {
      msg::Pose pose;
      if (m.getDataType() == kOdometryType) {
        const auto odometry = m.instantiate<nav_msgs::Odometry>();
        PF_CHECK(odometry) << what << " does not hold " << kOdometryType;
        PF_RETURN_IF_ERROR(ros_messages::from_ros_odometry(*odometry, what, &pose));
      } else {
        const auto stamped = m.instantiate<geometry_msgs::PoseStamped>();
        PF_CHECK(stamped) << what << " does not hold " << kPoseStampedType;
        PF_RETURN_IF_ERROR(ros_messages::from_ros_pose(*stamped, s.child_frame, what, &pose));
      }
      const auto stamp = admit(pose.header().stamp_ns());
      if (!stamp) return Status::Ok();
      if (s.output == 1 && T_M_O_) {  // object_pose: the markers' pose, moved to the box model's frame
        const msg::Pose markers = pose;
        pose = pose_to_msg(pose_from_msg(markers) * *T_M_O_, markers.header().stamp_ns(), markers.header().frame_id(),
                           markers.child_frame_id());
      }
      ctx.emit(pose_outputs_[static_cast<size_t>(s.output)], std::move(pose), *stamp);
      return Status::Ok();
    }
    case Kind::kOdometry: {
      const auto odometry = m.instantiate<nav_msgs::Odometry>();
      PF_CHECK(odometry) << what << " does not hold " << kOdometryType;
      msg::RobotState state;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_odometry(*odometry, what, &state));
      const auto stamp = admit(state.header().stamp_ns());
      if (!stamp) return Status::Ok();
      ctx.emit(odometry_, std::move(state), *stamp);
      return Status::Ok();
    }
    case Kind::kTwist: {
      const auto twist = m.instantiate<geometry_msgs::Twist>();
      PF_CHECK(twist) << what << " does not hold " << kTwistType;
      const auto stamp = admit(bag_ns + origin_ns_);
      if (!stamp) return Status::Ok();
      msg::Control control;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_twist(*twist, *stamp, what, &control));
      ctx.emit(cmd_vel_, std::move(control), *stamp);
      return Status::Ok();
    }
  }
  return Status::Ok();
}

Status RosbagSourceNode::close(Context&) {
  next_.reset();
  view_.reset();
  if (bag_) {
    try {
      bag_->close();
    } catch (const std::exception&) {
      // A bag opened for reading has nothing to flush.
    }
    bag_.reset();
  }
  return Status::Ok();
}

}  // namespace pushflow::rosbag_source
