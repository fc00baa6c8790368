// pushflow-bag-to-steplog: the pushes in a ROS 1 bag (robot and box poses, the commands) as the step log that
// pushflow-train-pnn reads. See README.md.

#include "pushes_from_poses.h"

#include <pnn/step_log.h>
#include <pushflow/pose_conversions.h>
#include <pose_text.h>
#include <ros_messages/bag_reader.h>
#include <tool_cli.h>

#include <Eigen/Geometry>

#include <cstdio>
#include <filesystem>
#include <functional>

namespace pushflow::bag_to_steplog {
namespace {

constexpr int kBadBag = 2;  // a bag that cannot be read, lacks a topic or holds a bad message
constexpr const char* kTool = "pushflow-bag-to-steplog";

PlanarStamped planar(const Eigen::Isometry3d& T, int64_t t_ns) {
  return {t_ns, T.translation().x(), T.translation().y(), yaw_of(Eigen::Matrix3d(T.linear()))};
}

// Every pose of a topic as planar poses of T_W_child * T_child_frame.
Status planar_poses(ros_messages::BagReader& bag, const std::string& topic, const Eigen::Isometry3d& T_child_frame,
                    std::vector<PlanarStamped>* out) {
  std::vector<msg::Pose> poses;
  PF_RETURN_IF_ERROR(bag.poses(topic, &poses));
  for (const msg::Pose& pose : poses) {
    Eigen::Isometry3d T;
    PF_RETURN_IF_ERROR(pose_from_msg(pose, bag.describe() + ", topic '" + topic + "'", &T));
    out->push_back(planar(T * T_child_frame, pose.header().stamp_ns()));
  }
  return Status::Ok();
}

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
  std::string robot, object, cmd_vel;
  PushesOptions options;
  bool overwrite = false;
  app.add_option("--bag", bag_path, "the ROS 1 bag")->option_text("B")->required();
  app.add_option("--out", out_path, "the step-log CSV to write")->option_text("FILE.csv")->required();
  app.add_option("--robot-pose-topic", robot, "T_W_R: geometry_msgs/PoseStamped or nav_msgs/Odometry")
      ->option_text("T")->required();
  app.add_option("--object-pose-topic", object, "the box (its marker) in W: PoseStamped or Odometry")
      ->option_text("T")->required();
  app.add_option("--cmd-vel-topic", cmd_vel, "the commands: geometry_msgs/Twist, at their bag time")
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
  if (std::string error; !t_m_o_text.empty() && !tool_cli::parse_pose_text(t_m_o_text, &T_M_O, &error)) {
    std::fprintf(stderr, "%s: --T-M-O %s\nsee %s --help\n", kTool, error.c_str(), kTool);
    return tool_cli::kUsageError;
  }
  std::error_code ec;
  if (std::filesystem::exists(out_path, ec) && !overwrite) {
    std::fprintf(stderr, "%s: --out '%s' already exists; choose another --out or pass --overwrite\n", kTool,
                 out_path.c_str());
    return tool_cli::kUsageError;
  }

  ros_messages::BagReader bag(bag_path);
  std::vector<PlanarStamped> robot_poses, object_poses;
  std::vector<CommandStamped> commands;
  std::vector<msg::Control> twists;
  const std::vector<std::string>& pose_types = ros_messages::BagReader::kPoseTypes;
  // One step at a time: each needs the one before it to have worked.
  const std::function<Status()> steps[] = {
      [&] { return bag.open(); },
      [&] { return bag.check(robot, "--robot-pose-topic", pose_types); },
      [&] { return bag.check(object, "--object-pose-topic", pose_types); },
      [&] { return bag.check(cmd_vel, "--cmd-vel-topic", {"geometry_msgs/Twist"}); },
      [&] { return planar_poses(bag, robot, Eigen::Isometry3d::Identity(), &robot_poses); },
      [&] { return planar_poses(bag, object, T_M_O, &object_poses); },
      [&] { return bag.twists(cmd_vel, &twists); }};
  for (const auto& step : steps)
    if (Status s = step(); !s.ok()) return fail(s, kBadBag);
  for (const msg::Control& c : twists) commands.push_back({c.header().stamp_ns(), c.v(), c.w()});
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
