#pragma once
// Reading a ROS 1 bag topic by topic, for tools that read a whole bag at once (pushflow-bag-to-steplog,
// pushflow-calibrate); graphs play bags through rosbag_source instead. Every error starts with "bag 'PATH'" and names
// the topic (and the message's index), as rosbag_source's do.
//
//   BagReader bag("run.bag");
//   PF_RETURN_IF_ERROR(bag.open());
//   PF_RETURN_IF_ERROR(bag.check("/mocap/robot/pose", "--robot-pose-topic", BagReader::kPoseTypes));
//   std::vector<msg::Pose> poses;
//   PF_RETURN_IF_ERROR(bag.poses("/mocap/robot/pose", &poses));
//
// Threading: thread-compatible.

#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pushflow::ros_messages {

class BagReader {
 public:
  // The datatypes poses() reads.
  static const std::vector<std::string> kPoseTypes;  // geometry_msgs/PoseStamped, nav_msgs/Odometry

  explicit BagReader(std::string path) : path_(std::move(path)) {}
  // Error for a path that is no file, or a file that is not a bag (or is cut short).
  Status open();
  // check_bag_topic (ros_messages.h) on the open bag: `role` is what asked for the topic (a flag, an output).
  Status check(const std::string& topic, const std::string& role, const std::vector<std::string>& accepted) const;
  // Every pose of a PoseStamped or Odometry topic, at its header stamp, in the bag's order. A PoseStamped's child
  // frame is named "child".
  Status poses(const std::string& topic, std::vector<msg::Pose>* out);
  // Every command of a Twist topic, stamped with its bag time (a Twist has none).
  Status twists(const std::string& topic, std::vector<msg::Control>* out);
  // Calls read(message, what) for every message of a topic; `what` names the bag, the topic and the index.
  Status each(const std::string& topic,
              const std::function<Status(const rosbag::MessageInstance&, const std::string&)>& read);
  // The camera mount T_R_C as rosbag_source reads it without its T_R_C parameter: the transform to the first
  // CameraInfo's frame on a tf2_msgs/TFMessage topic. `flag` is the tool's option that gives the mount instead.
  Status camera_mount(const std::string& info_topic, const std::string& tf_topic, const std::string& flag,
                      msg::Pose* T_R_C);
  std::string describe() const { return "bag '" + path_ + "'"; }
  rosbag::Bag& bag() { return bag_; }

 private:
  std::string path_;
  rosbag::Bag bag_;
  std::map<std::string, std::string> types_;
};

}  // namespace pushflow::ros_messages
