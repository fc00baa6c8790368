// The MoCap-free Husky graph end to end over a real rosmaster (started on a free port by this test): a bag of what a
// Husky publishes without motion capture (camera, wheel odometry, gyro), recorded from the simulated world by
// graphs/record_bag_mocap_free.pbtxt, is played with `rosbag play --clock` 5 s after `pushflow run
// graphs/robot_husky_mocap_free.pbtxt` has started (WALL clock, ROS's simulated time). The graph estimates the box's
// poses from the camera (the detector finds the box, the track follows it) and publishes non-zero commands on the
// Husky's cmd_vel topic, which this test subscribes to. Played without its IMU topic, the run warns about /imu/data and then stops with an error naming it, within
// silence_timeout_s.
#include <ros_bridge/ros_session.h>
#include <ros_bridge/testing/rosmaster.h>

#include <geometry_msgs/Twist.h>
#include <ros/spinner.h>
#include <ros/subscriber.h>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pushflow::ros_bridge::RosSession;
using pushflow::ros_bridge::testing::Rosmaster;

const fs::path kDir = fs::temp_directory_path() / ("pushflow_husky_mocap_free_" + std::to_string(::getpid()));
constexpr const char* kRecordSeconds = "6";
constexpr const char* kCmdVel = "/husky_velocity_controller/cmd_vel";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }
std::string graph(const std::string& name) { return quoted(std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/" + name); }
std::string cli() { return quoted(PUSHFLOW_CLI) + " "; }
std::string plugin_path() { return std::string(" --plugin-path ") + quoted(PUSHFLOW_PLUGIN_DIR); }

// A command started from the repository root (the graphs' relative model paths resolve there), its output into
// `log`; in a process group of its own, so that a test that fails stops all of it.
class Process {
 public:
  Process(const std::string& command, const fs::path& log) : log_(log) {
    const std::string line = "cd " + quoted(PUSHFLOW_SOURCE_DIR) + " && exec " + command + " > " +
                             quoted(log.string()) + " 2>&1";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    if (pid_ > 0) ::setpgid(pid_, pid_);
  }
  ~Process() {
    if (pid_ <= 0 || exited_) return;
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  // The exit code once it has exited within timeout_s; -1 (and killed) when it has not.
  int wait(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  bool started() const { return pid_ > 0; }
  std::string output() const { return read_text(log_); }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

std::pair<int, std::string> run(const std::string& command, double timeout_s) {
  static int n = 0;
  Process p(command, kDir / ("command_" + std::to_string(n++) + ".log"));
  const int rc = p.wait(timeout_s);
  return {rc, p.output()};
}

// The value of a metric in the run's table ("  pnp.poses   123"), or -1.
double metric(const std::string& output, const std::string& name) {
  std::smatch m;
  const std::regex line("(^|\\n)\\s*" + std::regex_replace(name, std::regex("\\."), "\\.") + "\\s+([-0-9.eE+]+)");
  return std::regex_search(output, m, line) ? std::stod(m[2]) : -1;
}

class RobotHuskyMocapFree : public ::testing::Test {
 protected:
  // One bag for both tests: kRecordSeconds of the simulated MoCap-free loop, the camera, odometry and gyro only.
  static void SetUpTestSuite() {
    if (std::string(ROSBAG_BIN).empty() || std::string(ROSMASTER_BIN).empty()) {
      skip_ = "no rosbag or rosmaster command (Debian packages python3-rosbag, ros-core)";
      return;
    }
    const pushflow::Status started = Rosmaster::start(&master_);
    if (!started.ok()) {
      skip_ = started.message();
      return;
    }
    ::setenv("ROS_MASTER_URI", master_->uri().c_str(), 1);
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    bag_ = kDir / "husky.bag";
    std::string sets;
    for (const char* node : {"record_camera", "record_base", "record_imu"})
      sets += std::string(" --set ") + node + ".bag_path=" + bag_.string();
    const auto [rc, out] = run(cli() + "run " + graph("record_bag_mocap_free.pbtxt") + plugin_path() +
                                   " --quiet --duration " + kRecordSeconds + sets,
                               120);
    record_rc_ = rc;
    record_log_ = out;
  }
  static void TearDownTestSuite() {
    master_.reset();
    fs::remove_all(kDir);
  }

  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_EQ(record_rc_, 0) << record_log_;
    ASSERT_TRUE(RosSession::acquire({}, &session_).ok());
    // The bag's stamps start at 0: it plays on ROS's simulated time (rosbag play --clock), which the graph's ROS
    // node reads when /use_sim_time is set before it starts.
    session_->handle().setParam("/use_sim_time", true);
  }

  // `pushflow run graphs/robot_husky_mocap_free.pbtxt` with `sets`, then `rosbag play --clock` of the bag 5 s later
  // with `play_options`; the run's exit code and output, and its wall time.
  struct Run {
    int rc = -1;
    std::string output, play_output;
    double wall_s = 0;
  };
  Run run_husky(const std::string& sets, const std::string& play_options, double timeout_s) {
    Run r;
    const auto start = Clock::now();
    Process husky(cli() + "run " + graph("robot_husky_mocap_free.pbtxt") + plugin_path() + sets,
                  kDir / "husky.log");
    EXPECT_TRUE(husky.started());
    std::this_thread::sleep_for(std::chrono::seconds(5));
    Process play(quoted(ROSBAG_BIN) + " play --clock --quiet " + quoted(bag_.string()) + play_options,
                 kDir / "play.log");
    r.rc = husky.wait(timeout_s);
    r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    r.output = husky.output();
    play.wait(10);
    r.play_output = play.output();
    return r;
  }

  static std::unique_ptr<Rosmaster> master_;
  static std::string skip_;
  static fs::path bag_;
  static int record_rc_;
  static std::string record_log_;
  std::shared_ptr<RosSession> session_;
};
std::unique_ptr<Rosmaster> RobotHuskyMocapFree::master_;
std::string RobotHuskyMocapFree::skip_;
fs::path RobotHuskyMocapFree::bag_;
int RobotHuskyMocapFree::record_rc_ = -1;
std::string RobotHuskyMocapFree::record_log_;

TEST_F(RobotHuskyMocapFree, TheBagHasTheCameraTheOdometryAndTheGyroAndNoMotionCapture) {
  const auto [rc, info] = run(quoted(ROSBAG_BIN) + " info " + quoted(bag_.string()), 30);
  ASSERT_EQ(rc, 0) << info;
  for (const char* line : {"/zed/left/image_rect_color\\s+[0-9]+ msgs\\s+: sensor_msgs/Image",
                           "/zed/left/camera_info\\s+[0-9]+ msgs\\s+: sensor_msgs/CameraInfo",
                           "/husky_velocity_controller/odom\\s+[0-9]+ msgs\\s+: nav_msgs/Odometry",
                           "/imu/data\\s+[0-9]+ msgs\\s+: sensor_msgs/Imu"})
    EXPECT_TRUE(std::regex_search(info, std::regex(line))) << line << " in\n" << info;
  const std::regex topic_line(" msgs? +: ");
  const std::ptrdiff_t topics =
      std::distance(std::sregex_iterator(info.begin(), info.end(), topic_line), std::sregex_iterator());
  EXPECT_EQ(topics, 4) << "those four only:\n" << info;
}

// The bag plays 5 s after the graph started: the detector finds the box, the camera's frames become box poses
// (track, pnp, estimator), and the controller's commands reach the Husky's cmd_vel topic, moving.
TEST_F(RobotHuskyMocapFree, TheGraphEstimatesTheBoxFromTheBagAndCommandsTheHusky) {
  std::atomic<int> commands{0}, moving{0};
  ros::Subscriber cmd_vel = session_->handle().subscribe<geometry_msgs::Twist>(
      kCmdVel, 100, [&](const geometry_msgs::Twist::ConstPtr& t) {
        ++commands;
        if (t->linear.x != 0 || t->angular.z != 0) ++moving;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // kRecordSeconds of bag after 5 s, and a second to spare; a lost IMU would stop it after 30 s, not before.
  const Run r = run_husky(" --duration 13 --set mppi.goal=5,0", "", 60);
  ASSERT_EQ(r.rc, 0) << r.output << "\nrosbag play:\n" << r.play_output;
  EXPECT_NE(r.output.find("sent nothing for 2"), std::string::npos)
      << "the 5 s before the bag: each topic warned about\n" << r.output;
  EXPECT_GT(metric(r.output, "localization.odometry_fused"), 200) << r.output;  // 50 Hz
  EXPECT_GT(metric(r.output, "localization.gyro_fused"), 400) << r.output;      // 100 Hz
  EXPECT_GT(metric(r.output, "camera.image_received"), 60) << r.output;        // 15 Hz
  EXPECT_EQ(metric(r.output, "base.odometry_rejected"), 0) << r.output;
  // The box found by the full-frame detector, then tracked: box poses from the camera for (nearly) every frame,
  // and the estimator's state became ready.
  EXPECT_GE(metric(r.output, "detector.frames_run"), 1) << r.output;
  EXPECT_GE(metric(r.output, "track.acquisitions"), 1) << r.output;
  EXPECT_GT(metric(r.output, "track.frames_tracking"), 60) << r.output;
  const double frames = metric(r.output, "pnp.frames");
  EXPECT_GT(frames, 60) << r.output;
  EXPECT_GE(metric(r.output, "pnp.no_pose"), 0) << r.output;
  EXPECT_LT(metric(r.output, "pnp.no_pose"), 0.1 * frames) << r.output;
  EXPECT_GE(metric(r.output, "estimator.time_to_ready_s"), 0) << r.output;
  EXPECT_EQ(metric(r.output, "estimator.malformed_poses"), 0) << r.output;
  EXPECT_GT(metric(r.output, "drive.cmd_vel_published"), 20) << r.output;
  // roscpp delivers on its own threads; the last commands may still be on their way when the graph has closed.
  pushflow::ros_bridge::testing::spin_until([&] { return moving > 10; }, {}, 2.0);
  EXPECT_GT(moving.load(), 10) << commands.load() << " Twists on " << kCmdVel << ", " << moving.load()
                               << " of them moving\n" << r.output;
}

// Played without /imu/data: the run warns about it every silence_warn_s while the other topics come, then stops with
// an error naming it once it has been silent for silence_timeout_s (counted from the graph's start).
TEST_F(RobotHuskyMocapFree, AnImuTopicThatNeverComesIsWarnedAboutThenStopsTheRunNamingIt) {
  const Run r = run_husky(" --duration 30 --set mppi.goal=5,0 --set base.silence_warn_s=1 --set "
                          "base.silence_timeout_s=8",
                          " --topics /zed/left/image_rect_color /zed/left/camera_info /husky_velocity_controller/odom",
                          40);
  ASSERT_NE(r.rc, -1) << "still running after 40 s\n" << r.output;
  EXPECT_NE(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("topic /imu/data (sensor_msgs/Imu) has sent nothing for"), std::string::npos) << r.output;
  const std::regex error("topic /imu/data \\(sensor_msgs/Imu\\) sent nothing for 8\\.[0-9] s since the graph started "
                          "\\(nothing received yet\\) \\(silence_timeout_s 8\\): stopping");
  EXPECT_TRUE(std::regex_search(r.output, error)) << r.output;
  EXPECT_EQ(r.output.find("topic /husky_velocity_controller/odom (nav_msgs/Odometry) sent nothing"), std::string::npos)
      << "the odometry came\n" << r.output;
  EXPECT_LT(r.wall_s, 8 + 6) << "at silence_timeout_s after the graph's start (and the plugins' loading)";
}

}  // namespace
