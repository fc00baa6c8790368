// End to end through the CLI: a short run of graphs/record_bag.pbtxt (the vision loop, recorded) is listed by the
// Debian `rosbag info`; graphs/replay_bag.pbtxt plays the bag through the estimator again and gives the recorded
// poses, pose by pose; a recording stopped by SIGINT leaves a bag that `rosbag info` reads; bad bags, missing topics
// and wrong types fail at open, naming the bag and the topic.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <geometry_msgs/PoseStamped.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <unistd.h>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::temp_directory_path() / ("pushflow_rosbag_replay_" + std::to_string(::getpid()));
const std::string kRecordSeconds = "3";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string cli() { return std::string("'") + PUSHFLOW_CLI + "' "; }
std::string plugin_path() { return std::string(" --plugin-path '") + PUSHFLOW_PLUGIN_DIR + "'"; }
std::string graph(const std::string& name) { return std::string(" '") + PUSHFLOW_SOURCE_DIR + "/graphs/" + name + "'"; }

// Runs a command from the repository root (the graphs' relative model paths resolve there); exit code and output.
std::pair<int, std::string> run(const std::string& command) {
  const fs::path log = kDir / "command.log";
  const int status = std::system(("cd '" PUSHFLOW_SOURCE_DIR "' && " + command + " > '" + log.string() + "' 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

std::string set_bag_path(const fs::path& bag) {
  std::string sets;
  for (const char* node : {"record_camera", "record_mocap", "record_prediction", "record_estimate", "record_cmd"})
    sets += std::string(" --set ") + node + ".bag_path=" + bag.string();
  return sets;
}

struct Pose {
  uint64_t stamp_ns;
  double x, y, z, qw, qx, qy, qz;
};

std::vector<Pose> poses_of(const fs::path& bag_path, const std::string& topic) {
  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::vector<Pose> out;
  for (const rosbag::MessageInstance& m : view) {
    const auto p = m.instantiate<geometry_msgs::PoseStamped>();
    out.push_back({p->header.stamp.toNSec(), p->pose.position.x, p->pose.position.y, p->pose.position.z,
                   p->pose.orientation.w, p->pose.orientation.x, p->pose.orientation.y, p->pose.orientation.z});
  }
  return out;
}

std::map<std::string, int> counts_of(const fs::path& bag_path) {
  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> counts;
  for (const rosbag::MessageInstance& m : view) ++counts[m.getTopic()];
  return counts;
}

class RosbagReplay : public ::testing::Test {
 protected:
  // One recorded run for every test: 3 s of the vision loop (45 camera frames, 360 motion-capture poses).
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    recorded_ = kDir / "run.bag";
    const auto [rc, out] = run(cli() + "run" + graph("record_bag.pbtxt") + plugin_path() + " --quiet --duration " +
                               kRecordSeconds + set_bag_path(recorded_));
    record_rc_ = rc;
    record_log_ = out;
  }
  static void TearDownTestSuite() { fs::remove_all(kDir); }
  void SetUp() override { ASSERT_EQ(record_rc_, 0) << record_log_; }

  static fs::path recorded_;
  static int record_rc_;
  static std::string record_log_;
};
fs::path RosbagReplay::recorded_;
int RosbagReplay::record_rc_ = -1;
std::string RosbagReplay::record_log_;

TEST_F(RosbagReplay, RosbagInfoListsTheRecordedTopicsAndCounts) {
  if (std::string(ROSBAG_BIN).empty()) GTEST_SKIP() << "no rosbag command (Debian package python3-rosbag)";
  const auto [rc, info] = run(std::string("'") + ROSBAG_BIN + "' info '" + recorded_.string() + "'");
  ASSERT_EQ(rc, 0) << info;
  const std::map<std::string, std::string> types = {
      {"/camera/image", "sensor_msgs/Image"},           {"/camera/camera_info", "sensor_msgs/CameraInfo"},
      {"/tf_static", "tf2_msgs/TFMessage"},             {"/mocap/robot/pose", "geometry_msgs/PoseStamped"},
      {"/mocap/object/pose", "geometry_msgs/PoseStamped"}, {"/odom", "nav_msgs/Odometry"},
      {"/prediction/object_pose", "geometry_msgs/PoseStamped"},
      {"/estimate/object_pose", "geometry_msgs/PoseStamped"}, {"/cmd_vel", "geometry_msgs/Twist"}};
  const auto counts = counts_of(recorded_);
  EXPECT_EQ(counts.size(), types.size());
  for (const auto& [topic, type] : types) {
    ASSERT_TRUE(counts.count(topic)) << topic;
    // e.g. "             /camera/image             45 msgs    : sensor_msgs/Image"
    const std::regex line(topic + "\\s+" + std::to_string(counts.at(topic)) + " msgs?\\s+: " + type);
    EXPECT_TRUE(std::regex_search(info, line)) << topic << " " << counts.at(topic) << " " << type << " in\n" << info;
  }
  EXPECT_NEAR(counts.at("/camera/image"), 15 * 3, 2);         // camera_hz 15
  EXPECT_EQ(counts.at("/camera/camera_info"), counts.at("/camera/image"));
  EXPECT_NEAR(counts.at("/mocap/robot/pose"), 120 * 3, 2);    // pose_hz 120
  EXPECT_EQ(counts.at("/tf_static"), 1);
  EXPECT_GT(counts.at("/estimate/object_pose"), 30);
}

TEST_F(RosbagReplay, ReplayThroughTheEstimatorGivesTheRecordedPoses) {
  // replay_bag.pbtxt, with the replay's estimates recorded into a second bag.
  const fs::path overlay = kDir / "replay_recorded.pbtxt", replayed = kDir / "replay.bag";
  std::ofstream(overlay) << "extends: \"" << PUSHFLOW_SOURCE_DIR << "/graphs/replay_bag.pbtxt\"\n"
                         << "node { name: \"record_replay\" plugin: \"rosbag_recorder\"\n"
                         << "       param { key: \"bag_path\" value: \"" << replayed.string() << "\" }\n"
                         << "       input { port: \"estimate\" from: \"pnp.object_pose\" } }\n";
  const auto [rc, out] = run(cli() + "run '" + overlay.string() + "'" + plugin_path() + " --set bag.bag_path=" +
                             recorded_.string());
  ASSERT_EQ(rc, 0) << out;
  const auto original = poses_of(recorded_, "/estimate/object_pose");
  const auto replay = poses_of(replayed, "/estimate/object_pose");
  ASSERT_GT(original.size(), 30u);
  ASSERT_EQ(replay.size(), original.size());
  for (size_t i = 0; i < original.size(); ++i) {
    SCOPED_TRACE("pose " + std::to_string(i) + " at " + std::to_string(original[i].stamp_ns) + " ns");
    EXPECT_EQ(replay[i].stamp_ns, original[i].stamp_ns);
    EXPECT_NEAR(replay[i].x, original[i].x, 1e-9);
    EXPECT_NEAR(replay[i].y, original[i].y, 1e-9);
    EXPECT_NEAR(replay[i].z, original[i].z, 1e-9);
    EXPECT_NEAR(replay[i].qw, original[i].qw, 1e-9);
    EXPECT_NEAR(replay[i].qx, original[i].qx, 1e-9);
    EXPECT_NEAR(replay[i].qy, original[i].qy, 1e-9);
    EXPECT_NEAR(replay[i].qz, original[i].qz, 1e-9);
  }
  // The run's figures: pose accuracy against the recorded motion capture, and no difference to the recorded
  // estimates (pose_error against /estimate/object_pose).
  EXPECT_TRUE(std::regex_search(out, std::regex("accuracy\\.add_mm\\s+[0-9]"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex("replay_difference\\.max_translation_error_m\\s+0\\n"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex("replay_difference\\.max_rotation_error_deg\\s+0\\n"))) << out;
}

TEST_F(RosbagReplay, ASigintDuringARecordingLeavesABagRosbagReads) {
  if (std::string(ROSBAG_BIN).empty()) GTEST_SKIP() << "no rosbag command (Debian package python3-rosbag)";
  const fs::path bag = kDir / "interrupted.bag", log = kDir / "interrupted.log";
  const std::string command = "cd '" PUSHFLOW_SOURCE_DIR "' && exec " + cli() + "run" + graph("record_bag.pbtxt") +
                              plugin_path() + " --quiet --duration 30" + set_bag_path(bag) + " > '" + log.string() +
                              "' 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once frames are being written (a few MB of images), well before the 30 s of graph time are over.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::error_code ec;
  while (std::chrono::steady_clock::now() < deadline && !(fs::exists(bag, ec) && fs::file_size(bag, ec) > 8'000'000))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << read_text(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_text(log);
  EXPECT_NE(read_text(log).find("stopped by SIGINT"), std::string::npos) << read_text(log);
  const auto [rc, info] = run(std::string("'") + ROSBAG_BIN + "' info '" + bag.string() + "'");
  ASSERT_EQ(rc, 0) << info;
  EXPECT_EQ(info.find("reindex"), std::string::npos) << info;  // closed: indexed, nothing to repair
  EXPECT_TRUE(std::regex_search(info, std::regex("/camera/image\\s+[1-9][0-9]* msgs?\\s+: sensor_msgs/Image"))) << info;
  EXPECT_TRUE(std::regex_search(info, std::regex("/mocap/robot/pose\\s+[1-9][0-9]* msgs?\\s+: geometry_msgs/PoseStamped")))
      << info;
}

TEST_F(RosbagReplay, BadBagsMissingTopicsAndWrongTypesFailAtOpen) {
  const fs::path truncated = kDir / "truncated.bag", text = kDir / "text.bag";
  {
    const std::string bytes = read_text(recorded_);
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
    std::ofstream(text) << "not a bag\n";
  }
  const std::string replay = cli() + "run" + graph("replay_bag.pbtxt") + plugin_path() + " --quiet";
  struct Case {
    std::string sets, expected;
  };
  const Case cases[] = {
      {" --set bag.bag_path=" + truncated.string(),
       "bag '" + truncated.string() + "' cannot be read, it is not a ROS 1 bag or it is cut short"},
      {" --set bag.bag_path=" + text.string(),
       "bag '" + text.string() + "' cannot be read, it is not a ROS 1 bag or it is cut short"},
      {" --set bag.bag_path=" + (kDir / "absent.bag").string(), "absent.bag' does not exist"},
      {" --set bag.bag_path=" + recorded_.string() + " --set bag.object_pose_topic=/optitrack/box",
       "bag '" + recorded_.string() + "' has no topic '/optitrack/box' (output object_pose); its topics: /camera/camera_info (sensor_msgs/CameraInfo)"},
      {" --set bag.bag_path=" + recorded_.string() + " --set bag.prediction_topic=/cmd_vel",
       "topic '/cmd_vel' (output prediction) is geometry_msgs/Twist, expected geometry_msgs/PoseStamped or nav_msgs/Odometry"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.sets);
    const auto [rc, out] = run(replay + c.sets);
    EXPECT_EQ(rc, 3) << out;  // a node failed to open
    EXPECT_NE(out.find(c.expected), std::string::npos) << out;
    EXPECT_NE(out.find("replay_bag.pbtxt:"), std::string::npos) << out;  // where: the node's place in the graph
  }
}

}  // namespace
