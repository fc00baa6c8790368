#include <ros_messages/bag_reader.h>

#include <ros_messages/ros_messages.h>

#include <sensor_msgs/CameraInfo.h>
#include <tf2_msgs/TFMessage.h>

#include <filesystem>

namespace pushflow::ros_messages {

const std::vector<std::string> BagReader::kPoseTypes = {"geometry_msgs/PoseStamped", "nav_msgs/Odometry"};

Status BagReader::open() {
  std::error_code ec;
  PF_CHECK(std::filesystem::is_regular_file(path_, ec)) << describe() << " does not exist (or is not a file)";
  try {
    bag_.open(path_, rosbag::bagmode::Read);
    types_ = bag_topic_types(bag_);
  } catch (const std::exception& e) {
    return StatusBuilder() << describe() << " cannot be read, it is not a ROS 1 bag or it is cut short: " << e.what();
  }
  return Status::Ok();
}

Status BagReader::check(const std::string& topic, const std::string& role,
                        const std::vector<std::string>& accepted) const {
  return check_bag_topic(types_, describe(), topic, role, accepted);
}

Status BagReader::each(const std::string& topic,
                       const std::function<Status(const rosbag::MessageInstance&, const std::string&)>& read) {
  try {
    rosbag::View view(bag_, rosbag::TopicQuery(topic));
    size_t index = 0;
    for (const rosbag::MessageInstance& m : view) {
      PF_RETURN_IF_ERROR(read(m, describe() + ", topic '" + topic + "', message " + std::to_string(index++)));
    }
  } catch (const std::exception& e) {
    return StatusBuilder() << describe() << ", topic '" << topic << "' cannot be read: " << e.what();
  }
  return Status::Ok();
}

Status BagReader::poses(const std::string& topic, std::vector<msg::Pose>* out) {
  return each(topic, [&](const rosbag::MessageInstance& m, const std::string& what) -> Status {
    msg::Pose pose;
    if (m.getDataType() == "nav_msgs/Odometry") {
      PF_RETURN_IF_ERROR(from_ros_odometry(*m.instantiate<nav_msgs::Odometry>(), what, &pose));
    } else {
      PF_RETURN_IF_ERROR(from_ros_pose(*m.instantiate<geometry_msgs::PoseStamped>(), "child", what, &pose));
    }
    out->push_back(std::move(pose));
    return Status::Ok();
  });
}

Status BagReader::twists(const std::string& topic, std::vector<msg::Control>* out) {
  return each(topic, [&](const rosbag::MessageInstance& m, const std::string& what) -> Status {
    msg::Control control;
    PF_RETURN_IF_ERROR(
        from_ros_twist(*m.instantiate<geometry_msgs::Twist>(), from_ros_time(m.getTime()), what, &control));
    out->push_back(std::move(control));
    return Status::Ok();
  });
}

Status BagReader::camera_mount(const std::string& info_topic, const std::string& tf_topic, const std::string& flag,
                               msg::Pose* T_R_C) {
  std::string camera_frame;
  PF_RETURN_IF_ERROR(each(info_topic, [&](const rosbag::MessageInstance& m, const std::string&) -> Status {
    if (camera_frame.empty()) camera_frame = m.instantiate<sensor_msgs::CameraInfo>()->header.frame_id;
    return Status::Ok();
  }));
  PF_CHECK(!camera_frame.empty()) << describe() << ": topic '" << info_topic << "' has no message";
  PF_RETURN_IF_ERROR(check(tf_topic, "the camera mount, without " + flag, {"tf2_msgs/TFMessage"}));
  bool found = false;
  PF_RETURN_IF_ERROR(each(tf_topic, [&](const rosbag::MessageInstance& m, const std::string& what) -> Status {
    if (!found)
      PF_RETURN_IF_ERROR(from_ros_tf(*m.instantiate<tf2_msgs::TFMessage>(), camera_frame, "", what, T_R_C, &found));
    return Status::Ok();
  }));
  PF_CHECK(found) << describe() << ": topic '" << tf_topic << "' has no transform of the camera frame '" << camera_frame
                  << "'; give the mount with " << flag;
  return Status::Ok();
}

}  // namespace pushflow::ros_messages
