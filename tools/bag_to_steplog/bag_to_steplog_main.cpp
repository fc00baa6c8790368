// pushflow-bag-to-steplog: the pushes in a ROS 1 bag (robot and box poses, the commands) as the step log that
// pushflow-train-pnn reads. See README.md.

#include "pushes_from_poses.h"

#include <pnn/step_log.h>
#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>
#include <tool_cli.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <Eigen/Geometry>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

namespace pushflow::bag_to_steplog {
namespace {

constexpr int kBadBag = 2;  // a bag that cannot be read, lacks a topic or holds a bad message
constexpr const char* kTool = "pushflow-bag-to-steplog";

struct Topic {
  const char* flag;
  std::string name;
  std::vector<std::string> types;  // accepted datatypes
};

// "x,y,z,qw,qx,qy,qz" as T_M_O; false with `error` set when it is not seven numbers with a rotation.
bool parse_pose(const std::string& text, Eigen::Isometry3d* T, std::string* error) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x)) {
      *error = "needs seven numbers x,y,z,qw,qx,qy,qz, got '" + text + "'";
      return false;
    }
    v.push_back(x);
  }
  if (v.size() != 7) {
    *error = "needs seven numbers x,y,z,qw,qx,qy,qz, got " + std::to_string(v.size()) + " in '" + text + "'";
    return false;
  }
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    *error = "has a quaternion of norm " + std::to_string(q.norm()) + ", not a rotation (norm 1): '" + text + "'";
    return false;
  }
  *T = Eigen::Isometry3d::Identity();
  T->linear() = q.normalized().toRotationMatrix();
  T->translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

PlanarStamped planar(const Eigen::Isometry3d& T, int64_t t_ns) {
  return {t_ns, T.translation().x(), T.translation().y(), yaw_of(Eigen::Matrix3d(T.linear()))};
}

class BagReader {
 public:
  explicit BagReader(std::string path) : path_(std::move(path)) {}

  Status open() {
    std::error_code ec;
    PF_CHECK(std::filesystem::is_regular_file(path_, ec)) << describe() << " does not exist (or is not a file)";
    try {
      bag_.open(path_, rosbag::bagmode::Read);
      types_ = ros_messages::bag_topic_types(bag_);
    } catch (const std::exception& e) {
      return StatusBuilder() << describe() << " cannot be read, it is not a ROS 1 bag or it is cut short: " << e.what();
    }
    return Status::Ok();
  }

  Status check(const Topic& topic) const {
    return ros_messages::check_bag_topic(types_, describe(), topic.name, topic.flag, topic.types);
  }

  // Every pose of a PoseStamped or Odometry topic, at its header stamp, as T_W_child * T_child_frame.
  Status poses(const Topic& topic, const Eigen::Isometry3d& T_child_frame, std::vector<PlanarStamped>* out) {
    return each(topic, [&](const rosbag::MessageInstance& m, const std::string& what) -> Status {
      msg::Pose pose;
      if (m.getDataType() == "nav_msgs/Odometry") {
        const auto odometry = m.instantiate<nav_msgs::Odometry>();
        PF_RETURN_IF_ERROR(ros_messages::from_ros_odometry(*odometry, what, &pose));
      } else {
        const auto stamped = m.instantiate<geometry_msgs::PoseStamped>();
        PF_RETURN_IF_ERROR(ros_messages::from_ros_pose(*stamped, "child", what, &pose));
      }
      Eigen::Isometry3d T;
      PF_RETURN_IF_ERROR(pose_from_msg(pose, what, &T));
      out->push_back(planar(T * T_child_frame, pose.header().stamp_ns()));
      return Status::Ok();
    });
  }

  // Every command of a Twist topic, at its bag time (a Twist has no stamp).
  Status commands(const Topic& topic, std::vector<CommandStamped>* out) {
    return each(topic, [&](const rosbag::MessageInstance& m, const std::string& what) -> Status {
      const int64_t t_ns = ros_messages::from_ros_time(m.getTime());
      msg::Control control;
      PF_RETURN_IF_ERROR(ros_messages::from_ros_twist(*m.instantiate<geometry_msgs::Twist>(), t_ns, what, &control));
      out->push_back({t_ns, control.v(), control.w()});
      return Status::Ok();
    });
  }

  std::string describe() const { return "bag '" + path_ + "'"; }

 private:
  template <typename F>
  Status each(const Topic& topic, F&& read) {
    try {
      rosbag::View view(bag_, rosbag::TopicQuery(topic.name));
      size_t index = 0;
      for (const rosbag::MessageInstance& m : view) {
        const std::string what = describe() + ", topic '" + topic.name + "', message " + std::to_string(index++);
        PF_RETURN_IF_ERROR(read(m, what));
      }
    } catch (const std::exception& e) {
      return StatusBuilder() << describe() << ", topic '" << topic.name << "' cannot be read: " << e.what();
    }
    return Status::Ok();
  }

  std::string path_;
  rosbag::Bag bag_;
  std::map<std::string, std::string> types_;
};

int fail(const Status& status, int code) {
  std::fprintf(stderr, "%s: %s\n", kTool, status.message().c_str());
  return code;
}

int run(int argc, char** argv) {
  CLI::App app;
  tool_cli::configure(&app, std::string("usage: ") + kTool +
                                " --bag B --out FILE.csv --robot-pose-topic T --object-pose-topic T --cmd-vel-topic T\n"
                                "       [--T-M-O x,y,z,qw,qx,qy,qz] [options]\n\n"
                                "Turns the pushes in a ROS 1 bag (robot and box poses, e.g. from motion capture, and\n"
                                "the robot's commands) into the step log pushflow-train-pnn reads: one row per command,\n"
                                "with the robot and box pose interpolated at the command and their velocities from\n"
                                "the poses. Episodes are cut where a pose stream pauses or jumps (a reset).",
                      "exit status: 0 done, 1 bad command line, 2 a bag that cannot be read, lacks a topic or\n"
                      "holds a bad message (named), 3 the step log cannot be written or would be empty");
  std::string bag_path, out_path, t_m_o_text;
  Topic robot{"--robot-pose-topic", "", {"geometry_msgs/PoseStamped", "nav_msgs/Odometry"}};
  Topic object{"--object-pose-topic", "", {"geometry_msgs/PoseStamped", "nav_msgs/Odometry"}};
  Topic cmd_vel{"--cmd-vel-topic", "", {"geometry_msgs/Twist"}};
  PushesOptions options;
  bool overwrite = false;
  app.add_option("--bag", bag_path, "the ROS 1 bag")->option_text("B")->required();
  app.add_option("--out", out_path, "the step-log CSV to write")->option_text("FILE.csv")->required();
  app.add_option("--robot-pose-topic", robot.name, "T_W_R: geometry_msgs/PoseStamped or nav_msgs/Odometry")
      ->option_text("T")->required();
  app.add_option("--object-pose-topic", object.name, "the box (its marker) in W: PoseStamped or Odometry")
      ->option_text("T")->required();
  app.add_option("--cmd-vel-topic", cmd_vel.name, "the commands: geometry_msgs/Twist, at their bag time")
      ->option_text("T")->required();
  app.add_option("--T-M-O", t_m_o_text,
                 "the box model frame in its marker frame, x,y,z (m),qw,qx,qy,qz (default: identity, the marker is "
                 "the model frame; pushflow-calibrate estimates it)")
      ->option_text("POSE");
  app.add_option("--velocity-window-s", options.velocity_window_s,
                 "half-width of the central difference that gives the velocities (default 0.02)")
      ->option_text("S")->transform(tool_cli::Number(0, 10, /*min_exclusive=*/true));
  app.add_option("--max-gap-s", options.max_gap_s, "a pose stream silent this long ends an episode (default 0.5)")
      ->option_text("S")->transform(tool_cli::Number(0, 1e6, true));
  app.add_option("--jump-m", options.jump_m, "consecutive poses this far apart start a new episode (default 0.25)")
      ->option_text("M")->transform(tool_cli::Number(0, 1e6, true));
  app.add_option("--jump-rad", options.jump_rad, "... or turned this far (default 0.5)")
      ->option_text("RAD")->transform(tool_cli::Number(0, 10, true));
  app.add_flag("--overwrite", overwrite, "replace an existing --out");
  if (const int rc = tool_cli::parse(&app, kTool, argc, argv); rc >= 0) return rc;

  Eigen::Isometry3d T_M_O = Eigen::Isometry3d::Identity();
  if (std::string error; !t_m_o_text.empty() && !parse_pose(t_m_o_text, &T_M_O, &error)) {
    std::fprintf(stderr, "%s: --T-M-O %s\nsee %s --help\n", kTool, error.c_str(), kTool);
    return tool_cli::kUsageError;
  }
  std::error_code ec;
  if (std::filesystem::exists(out_path, ec) && !overwrite) {
    std::fprintf(stderr, "%s: --out '%s' already exists; choose another --out or pass --overwrite\n", kTool,
                 out_path.c_str());
    return tool_cli::kUsageError;
  }

  BagReader bag(bag_path);
  std::vector<PlanarStamped> robot_poses, object_poses;
  std::vector<CommandStamped> commands;
  for (const Status& s : {bag.open(), bag.check(robot), bag.check(object), bag.check(cmd_vel)})
    if (!s.ok()) return fail(s, kBadBag);
  for (const Status& s : {bag.poses(robot, Eigen::Isometry3d::Identity(), &robot_poses),
                          bag.poses(object, T_M_O, &object_poses), bag.commands(cmd_vel, &commands)})
    if (!s.ok()) return fail(s, kBadBag);
  std::fprintf(stderr, "%s: %zu robot poses, %zu object poses, %zu commands\n", bag.describe().c_str(),
               robot_poses.size(), object_poses.size(), commands.size());

  std::vector<StepRow> rows;
  PushesSummary summary;
  if (Status s = pushes_from_poses(robot_poses, object_poses, commands, options, &rows, &summary); !s.ok())
    return fail(s.prepend(bag.describe() + ": "), kBadBag);
  if (rows.empty()) {
    return fail(Status::Error(bag.describe() + ": none of its " + std::to_string(commands.size()) +
                              " commands has robot and object poses around it; no step log written"),
                3);
  }
  pnn::StepLogWriter writer;
  if (Status s = writer.open(out_path); !s.ok()) return fail(s, 3);
  for (const StepRow& row : rows) writer.write(std::to_string(row.episode), row.t_s, row.state, row.u_v, row.u_w);
  if (Status s = writer.close(); !s.ok()) return fail(s, 3);
  std::printf("wrote %s: %d rows in %d episodes (%d commands without poses around them left out)\n",
              out_path.c_str(), summary.commands_used, summary.episodes, summary.commands_outside);
  return 0;
}

}  // namespace
}  // namespace pushflow::bag_to_steplog

int main(int argc, char** argv) { return pushflow::bag_to_steplog::run(argc, argv); }
