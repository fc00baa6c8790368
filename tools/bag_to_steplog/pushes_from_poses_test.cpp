#include "pushes_from_poses.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pushflow::bag_to_steplog {
namespace {

using pnn::kObjectOmega;
using pnn::kObjectTheta;
using pnn::kObjectVx;
using pnn::kObjectVy;
using pnn::kObjectX;
using pnn::kObjectY;
using pnn::kRobotTheta;
using pnn::kRobotV;
using pnn::kRobotW;
using pnn::kRobotX;
using pnn::kRobotY;

constexpr int64_t kMs = 1'000'000;

// Poses at 100 Hz over [t0, t1] ms of a body that starts at (x0, y0, yaw0) and moves at (vx, vy) in W, turning at w.
std::vector<PlanarStamped> moving(int64_t t0_ms, int64_t t1_ms, double x0, double y0, double yaw0, double vx,
                                  double vy, double w) {
  std::vector<PlanarStamped> poses;
  for (int64_t t = t0_ms; t <= t1_ms; t += 10) {
    const double s = static_cast<double>(t - t0_ms) * 1e-3;
    poses.push_back({t * kMs, x0 + vx * s, y0 + vy * s, std::remainder(yaw0 + w * s, 2 * M_PI)});
  }
  return poses;
}

std::vector<CommandStamped> commands_every_100ms(int64_t t0_ms, int64_t t1_ms) {
  std::vector<CommandStamped> commands;
  for (int64_t t = t0_ms; t <= t1_ms; t += 100) commands.push_back({t * kMs, 0.3 + 1e-3 * static_cast<double>(t), -0.2});
  return commands;
}

TEST(PushesFromPoses, ARowPerCommandWithTheStatesInterpolatedAndDifferentiated) {
  // The robot drives along its heading (30 deg) at 0.4 m/s, turning at 0.5 rad/s; the box slides at (0.3, 0.1).
  const double heading = M_PI / 6;
  const auto robot = moving(0, 2000, 1.0, 2.0, heading, 0.4 * std::cos(heading), 0.4 * std::sin(heading), 0.5);
  const auto object = moving(0, 2000, 1.7, 2.3, 0.2, 0.3, 0.1, -0.25);
  // Commands half-way between two poses, from 50 ms: positions are interpolated, not picked.
  std::vector<CommandStamped> commands = commands_every_100ms(0, 1900);
  for (CommandStamped& c : commands) c.t_ns += 5 * kMs;
  std::vector<StepRow> rows;
  PushesSummary summary;
  ASSERT_TRUE(pushes_from_poses(robot, object, commands, {}, &rows, &summary).ok());
  ASSERT_EQ(rows.size(), commands.size());
  EXPECT_EQ(summary.episodes, 1);
  EXPECT_EQ(summary.commands_outside, 0);
  for (size_t i = 0; i < rows.size(); ++i) {
    const StepRow& row = rows[i];
    const double s = static_cast<double>(commands[i].t_ns) * 1e-9;
    EXPECT_EQ(row.episode, 0);
    EXPECT_DOUBLE_EQ(row.t_s, s);
    EXPECT_NEAR(row.state(kRobotX), 1.0 + 0.4 * std::cos(heading) * s, 1e-5);
    EXPECT_NEAR(row.state(kRobotY), 2.0 + 0.4 * std::sin(heading) * s, 1e-5);
    EXPECT_NEAR(row.state(kRobotTheta), heading + 0.5 * s, 1e-5);
    // v along the heading of the moment: the path is straight while the body turns, so v = 0.4 cos(0.5 s).
    EXPECT_NEAR(row.state(kRobotV), 0.4 * std::cos(0.5 * s), 1e-3) << "at " << s << " s";
    EXPECT_NEAR(row.state(kRobotW), 0.5, 1e-4);
    EXPECT_NEAR(row.state(kObjectX), 1.7 + 0.3 * s, 1e-5);
    EXPECT_NEAR(row.state(kObjectY), 2.3 + 0.1 * s, 1e-5);
    EXPECT_NEAR(row.state(kObjectTheta), 0.2 - 0.25 * s, 1e-5);
    EXPECT_NEAR(row.state(kObjectVx), 0.3, 1e-4);
    EXPECT_NEAR(row.state(kObjectVy), 0.1, 1e-4);
    EXPECT_NEAR(row.state(kObjectOmega), -0.25, 1e-4);
    EXPECT_FLOAT_EQ(row.u_v, static_cast<float>(commands[i].v));
    EXPECT_FLOAT_EQ(row.u_w, -0.2f);
  }
}

TEST(PushesFromPoses, YawCrossingPiStaysContinuousInTheVelocityAndWrapsInThePose) {
  // A body turning at 1 rad/s through +pi: its yaw jumps from +pi to -pi in the poses.
  const auto robot = moving(0, 1000, 0, 0, M_PI - 0.5, 0, 0, 1.0);
  const auto object = moving(0, 1000, 1, 0, 0, 0, 0, 0);
  std::vector<StepRow> rows;
  PushesSummary summary;
  ASSERT_TRUE(pushes_from_poses(robot, object, commands_every_100ms(0, 1000), {}, &rows, &summary).ok());
  ASSERT_EQ(rows.size(), 11u);
  EXPECT_EQ(summary.episodes, 1);  // the wrap is no jump
  for (const StepRow& row : rows) {
    const double s = row.t_s;
    EXPECT_NEAR(std::remainder(row.state(kRobotTheta) - (M_PI - 0.5 + s), 2 * M_PI), 0, 1e-5);
    EXPECT_LE(std::abs(row.state(kRobotTheta)), M_PI + 1e-6);
    EXPECT_NEAR(row.state(kRobotW), 1.0, 1e-4);
  }
}

TEST(PushesFromPoses, AResetStartsANewEpisodeAndTheCommandsAcrossItAreLeftOut) {
  // Two trials of 1 s: the robot is carried back 2 m between them (a jump between two consecutive poses), the box
  // likewise. The command at 1.005 s falls between the trials.
  auto robot = moving(0, 1000, 0, 0, 0, 0.3, 0, 0);
  const auto robot2 = moving(1010, 2000, 0, 0, 0, 0.3, 0, 0);
  robot.insert(robot.end(), robot2.begin(), robot2.end());
  auto object = moving(0, 1000, 0.7, 0, 0, 0.3, 0, 0);
  const auto object2 = moving(1010, 2000, 0.7, 0, 0, 0.3, 0, 0);
  object.insert(object.end(), object2.begin(), object2.end());
  std::vector<CommandStamped> commands = commands_every_100ms(0, 2000);
  commands.push_back({1005 * kMs, 0, 0});
  std::sort(commands.begin(), commands.end(), [](auto& a, auto& b) { return a.t_ns < b.t_ns; });
  std::vector<StepRow> rows;
  PushesSummary summary;
  ASSERT_TRUE(pushes_from_poses(robot, object, commands, {}, &rows, &summary).ok());
  EXPECT_EQ(summary.episodes, 2);
  EXPECT_EQ(summary.commands_outside, 1);  // 1.005 s: no pose of either trial on both sides of it
  EXPECT_EQ(summary.commands_used, 21);  // 0.0..1.0 s and 1.1..2.0 s
  for (const StepRow& row : rows) {
    EXPECT_EQ(row.episode, row.t_s <= 1.0 ? 0 : 1) << "at " << row.t_s << " s";
    // Velocities stay those of the motion at the trials' ends (one-sided there), not of the jump.
    EXPECT_NEAR(row.state(kRobotV), 0.3, 1e-4) << "at " << row.t_s << " s";
    EXPECT_NEAR(row.state(kObjectVx), 0.3, 1e-4) << "at " << row.t_s << " s";
  }
}

TEST(PushesFromPoses, ASilentStreamEndsTheEpisode) {
  auto robot = moving(0, 3000, 0, 0, 0, 0.1, 0, 0);
  // The box's motion capture loses it from 1 s to 2 s (no pose for 1 s > max_gap_s).
  auto object = moving(0, 1000, 0.7, 0, 0, 0.1, 0, 0);
  const auto later = moving(2000, 3000, 0.9, 0, 0, 0.1, 0, 0);
  object.insert(object.end(), later.begin(), later.end());
  std::vector<StepRow> rows;
  PushesSummary summary;
  ASSERT_TRUE(pushes_from_poses(robot, object, commands_every_100ms(0, 3000), {}, &rows, &summary).ok());
  EXPECT_EQ(summary.episodes, 2);
  EXPECT_EQ(summary.commands_outside, 9);  // 1.1 .. 1.9 s
  PushesOptions patient;
  patient.max_gap_s = 2.0;
  ASSERT_TRUE(pushes_from_poses(robot, object, commands_every_100ms(0, 3000), patient, &rows, &summary).ok());
  EXPECT_EQ(summary.episodes, 1);
  EXPECT_EQ(summary.commands_outside, 0);
}

TEST(PushesFromPoses, StreamsOutOfOrderOrEmptyAreErrorsNamingThem) {
  const auto robot = moving(0, 1000, 0, 0, 0, 0.1, 0, 0);
  auto object = moving(0, 1000, 1, 0, 0, 0, 0, 0);
  std::swap(object[3], object[4]);
  std::vector<StepRow> rows;
  PushesSummary summary;
  Status s = pushes_from_poses(robot, object, commands_every_100ms(0, 1000), {}, &rows, &summary);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("object poses go back in time at pose 4"), std::string::npos) << s.message();
  s = pushes_from_poses({}, object, commands_every_100ms(0, 1000), {}, &rows, &summary);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no robot poses"), std::string::npos) << s.message();
  s = pushes_from_poses(robot, robot, {}, {}, &rows, &summary);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no commands"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::bag_to_steplog
