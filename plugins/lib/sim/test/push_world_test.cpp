// PushWorld: base kinematics, pushing physics, trials and episodes, determinism, command checks, asset errors.

#include <pushflow/assets.h>
#include <sim/box_model.h>
#include <sim/push_world.h>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <memory>

namespace pushflow::sim {
namespace {

std::unique_ptr<PushWorld> make_world(const PushWorldConfig& config = PushWorldConfig()) {
  std::unique_ptr<PushWorld> world;
  const Status s = PushWorld::create(config, &world);
  EXPECT_TRUE(s.ok()) << s.message();
  return world;
}

// A trial with no randomness: nominal friction and mass, robot centred and square behind the box.
TrialParameters square_trial(const PushWorld& world, double lateral_offset_m = 0.0) {
  TrialParameters t = world.draw_trial(1, {5.0, 0.0});
  t.ground_friction = 0.4;
  t.box_mass_kg = 4.0;
  t.box_com_offset_m.setZero();
  t.robot_yaw_rad = 0;
  t.box_yaw_offset_rad = 0;
  t.lateral_offset_m = lateral_offset_m;
  return t;
}

// Moves the box out of the robot's way so the base drives freely.
void park_box_far_away(PushWorld& world) {
  ObjectPlanarState far;
  far.x = 50;
  far.y = 50;
  RobotPlanarState robot;
  world.teleport(robot, far);
}

TEST(PushWorldKinematics, StraightCommandIsTrackedInTheRobotFrame) {
  auto world = make_world();
  world->reset(3);
  park_box_far_away(*world);
  for (int i = 0; i < 20; ++i) {  // 2 s at 10 Hz, the command rate of the pushing controller
    world->set_command(0.5, 0.0);
    world->advance_by(0.1);
  }
  const RobotPlanarState s = world->robot_state();
  EXPECT_NEAR(s.v, 0.5, 0.005);
  EXPECT_NEAR(s.w, 0.0, 1e-6);
  EXPECT_NEAR(s.y, 0.0, 1e-6);
  EXPECT_NEAR(s.theta, 0.0, 1e-6);
  // 2 s at 0.5 m/s, less half the 1/6 s ramp at 3 m/s^2 and the servo lag (tau = 0.02 s).
  EXPECT_NEAR(s.x, 1.0 - 0.5 * (0.5 / 3.0) / 2 - 0.5 * 0.02, 0.01);
}

TEST(PushWorldKinematics, TurningCommandFollowsAnArcWithoutSideSlip) {
  auto world = make_world();
  world->reset(3);
  park_box_far_away(*world);
  auto drive = [&](double seconds) {
    for (int i = 0; i < std::lround(seconds * 10); ++i) {
      world->set_command(0.5, 0.5);
      world->advance_by(0.1);
    }
  };
  drive(1.0);  // past the ramps
  const RobotPlanarState a = world->robot_state();
  drive(1.0);
  const RobotPlanarState b = world->robot_state();
  EXPECT_NEAR(b.v, 0.5, 0.005);
  EXPECT_NEAR(b.w, 0.5, 0.005);
  EXPECT_NEAR(std::remainder(b.theta - a.theta, 2 * M_PI), 0.5, 0.005);
  // On a circle of radius v / w = 1 m, 0.5 rad of heading is a chord of 2 sin(0.25) m.
  EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), 2 * std::sin(0.25), 0.005);
  // The chord's direction is the mean heading: a differential drive does not slide sideways.
  EXPECT_NEAR(std::atan2(b.y - a.y, b.x - a.x), 0.5 * (a.theta + b.theta), 0.005);
}

TEST(PushWorldKinematics, VelocityAndAccelerationLimitsHold) {
  auto world = make_world();
  world->reset(3);
  park_box_far_away(*world);
  EXPECT_EQ(world->set_command(5.0, -9.0), CommandResult::kClamped);
  world->advance_by(0.1);
  // 0.1 s at 3 m/s^2 and 6 rad/s^2 from rest; a first-order servo trails a ramp of slope a by a * tau.
  EXPECT_NEAR(world->robot_state().v, 0.3 - 3.0 * 0.02, 0.01);
  EXPECT_NEAR(world->robot_state().w, -0.6 + 6.0 * 0.02, 0.02);
  world->advance_by(0.1);
  EXPECT_NEAR(world->robot_state().v, 0.6 - 3.0 * 0.02, 0.01);
  world->set_command(5.0, -9.0);
  world->advance_by(0.5);
  EXPECT_NEAR(world->robot_state().v, 1.0, 0.005);
  EXPECT_NEAR(world->robot_state().w, -2.0, 0.01);
}

TEST(PushWorldPhysics, PushedBoxMovesAheadOfTheRobot) {
  auto world = make_world();
  world->reset(square_trial(*world));
  const ObjectPlanarState start = world->object_state();
  EXPECT_TRUE(world->in_contact());
  for (int i = 0; i < 30; ++i) {
    world->set_command(0.5, 0.0);
    world->advance_by(0.1);
  }
  const ObjectPlanarState end = world->object_state();
  EXPECT_GT(end.x - start.x, 1.2);
  EXPECT_NEAR(end.vx, 0.5, 0.05);
  EXPECT_TRUE(world->in_contact());
  EXPECT_EQ(world->episode().phase, EpisodePhase::kRunning);
  // The box stays ahead of the bumper: centre at half the robot length plus half the pushed depth (0.33 m).
  const RobotPlanarState robot = world->robot_state();
  EXPECT_NEAR(end.x - robot.x, 0.495 + 0.165, 0.02);
}

TEST(PushWorldPhysics, UntouchedBoxStaysPut) {
  auto world = make_world();
  world->reset(square_trial(*world));
  RobotPlanarState robot;
  robot.x = -5;
  ObjectPlanarState box = world->object_state();
  world->teleport(robot, box);
  world->advance_by(0.2);  // settle onto the floor
  const ObjectPlanarState a = world->object_state();
  for (int i = 0; i < 30; ++i) {
    world->set_command(0.0, 0.0);
    world->advance_by(0.1);
  }
  const ObjectPlanarState b = world->object_state();
  EXPECT_LT(std::hypot(b.x - a.x, b.y - a.y), 1e-3);
  EXPECT_LT(std::abs(b.theta - a.theta), 1e-3);
  EXPECT_LT(std::hypot(b.vx, b.vy), 1e-3);
}

// How far the box turns (rad) in 1.5 s of pushing straight at 0.4 m/s from a square start, robot at `offset`.
double yaw_turned_by_straight_push(double offset) {
  auto world = make_world();
  world->reset(square_trial(*world, offset));
  const double yaw0 = world->object_state().theta;
  for (int i = 0; i < 15; ++i) {
    world->set_command(0.4, 0.0);
    world->advance_by(0.1);
  }
  return std::remainder(world->object_state().theta - yaw0, 2 * M_PI);
}

// A flat bumper that covers the box's friction centre pushes it straight (stable pushing), whatever the offset.
TEST(PushWorldPhysics, CentredFlatPushDoesNotTurnTheBox) {
  for (double offset : {0.0, 0.1, -0.1}) {
    EXPECT_LT(std::abs(yaw_turned_by_straight_push(offset)), 0.03) << "offset " << offset;
  }
}

// Pushing only left of the box's centre (robot offset to +y, bumper edge short of the centre) is a clockwise
// torque: the box turns to negative yaw, and the mirrored push turns it the other way.
TEST(PushWorldPhysics, OffCentrePushTurnsTheBoxAwayFromTheContact) {
  for (double offset : {0.45, -0.45}) {
    const double turned = yaw_turned_by_straight_push(offset);
    EXPECT_GT(std::abs(turned), 0.1) << "offset " << offset;
    EXPECT_LT(turned * offset, 0.0) << "offset " << offset << " turned " << turned;
  }
}

// A box yawed against the bumper touches it with one corner and swings flat onto it.
TEST(PushWorldPhysics, YawedBoxAlignsWithTheBumper) {
  for (double yaw : {0.35, -0.35}) {
    auto world = make_world();
    TrialParameters t = square_trial(*world);
    t.box_yaw_offset_rad = yaw;
    world->reset(t);
    for (int i = 0; i < 25; ++i) {
      world->set_command(0.4, 0.0);
      world->advance_by(0.1);
    }
    const double relative = std::remainder(world->object_state().theta - (-M_PI / 2) - world->robot_state().theta,
                                           2 * M_PI);
    EXPECT_LT(std::abs(relative), 0.1) << "initial yaw " << yaw << ", now " << relative;
    EXPECT_TRUE(world->in_contact());
  }
}

TEST(PushWorldTrials, StartInContactWithinTheInitialConditionRanges) {
  auto world = make_world();
  const RandomizationConfig& z = world->config().randomization;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    world->reset(seed);
    const TrialParameters& t = world->trial();
    EXPECT_TRUE(world->in_contact()) << "seed " << seed;
    EXPECT_LE(std::abs(t.robot_yaw_rad), z.robot_yaw_max_rad);
    EXPECT_LE(std::abs(t.box_yaw_offset_rad), z.box_yaw_max_rad);
    EXPECT_LE(std::abs(t.lateral_offset_m), 0.245 + 1e-12);
    EXPECT_GE(t.ground_friction, z.ground_friction_min);
    EXPECT_LE(t.ground_friction, z.ground_friction_max);
    EXPECT_GE(t.box_mass_kg, z.box_mass_min_kg);
    EXPECT_LE(t.box_mass_kg, z.box_mass_max_kg);
    EXPECT_NEAR(world->robot_state().theta, t.robot_yaw_rad, 1e-9);
    // Long face pushed: x_O across the push direction, so the box yaw is -90 deg plus the drawn offset.
    EXPECT_NEAR(std::remainder(world->object_state().theta - (-M_PI / 2 + t.box_yaw_offset_rad), 2 * M_PI), 0, 1e-9);
    // Nothing overlaps at the start: one step must not kick the box.
    world->step();
    EXPECT_LT(std::hypot(world->object_state().vx, world->object_state().vy), 0.05) << "seed " << seed;
  }
}

TEST(PushWorldTrials, TrialPhysicsIsApplied) {
  auto world = make_world();
  TrialParameters t = square_trial(*world);
  t.box_mass_kg = 3.7;
  t.ground_friction = 0.45;
  t.box_com_offset_m = Eigen::Vector3d(0.02, -0.01, 0);
  world->reset(t);
  const mjModel* m = world->mujoco_model();
  const int box = mj_name2id(m, mjOBJ_BODY, "box");
  EXPECT_DOUBLE_EQ(m->body_mass[box], 3.7);
  EXPECT_DOUBLE_EQ(m->body_ipos[3 * box], 0.02);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "floor")], 0.45);
}

TEST(PushWorldEpisodes, TimeoutWhenTheRobotWaitsInContact) {
  PushWorldConfig config;
  config.episode.timeout_s = 1.0;
  auto world = make_world(config);
  world->reset(square_trial(*world));
  world->advance_by(0.9);
  EXPECT_EQ(world->episode().phase, EpisodePhase::kRunning);
  world->advance_by(0.2);
  EXPECT_EQ(world->episode().phase, EpisodePhase::kTimeout);
  EXPECT_EQ(world->episode().end_ns - world->episode().start_ns, 1'000'000'000);
}

TEST(PushWorldEpisodes, ContactLostWhenTheRobotBacksAway) {
  auto world = make_world();
  world->reset(square_trial(*world));
  for (int i = 0; i < 20 && !world->episode().ended(); ++i) {
    world->set_command(-0.5, 0.0);
    world->advance_by(0.1);
  }
  EXPECT_EQ(world->episode().phase, EpisodePhase::kContactLost) << world->episode().detail;
  // Contact ends within the first ~0.1 s of backing off; the episode ends contact_lost_s (1 s) later.
  const double t_s = (world->episode().end_ns - world->episode().start_ns) * 1e-9;
  EXPECT_GT(t_s, 1.0);
  EXPECT_LT(t_s, 1.3);
}

TEST(PushWorldEpisodes, SuccessWhenTheBoxArrivesAtTheGoal) {
  PushWorldConfig config;
  config.episode.arrival_radius_m = 0.2;
  auto world = make_world(config);
  TrialParameters t = square_trial(*world);
  t.goal_xy_m = Eigen::Vector2d(1.0, 0.0);
  world->reset(t);
  world->set_command(0.5, 0.0);
  for (int i = 0; i < 6000 && !world->episode().ended(); ++i) {
    if (i % 60 == 0) world->set_command(0.5, 0.0);
    world->step();
  }
  EXPECT_EQ(world->episode().phase, EpisodePhase::kSuccess) << world->episode().detail;
  EXPECT_NEAR(world->object_state().x, 0.8, 0.002);
}

// Without the box-box guard in push_world.cpp, MuJoCo 2.2 reports a contact 0.85 m deep when the bumper meets a
// corner of the box at an angle, and some starts (seeds 5002, 5011, 5057, 5167 and 5270 among them) fire the box
// away faster than the robot drives. Checked over 400 randomized starts.
TEST(PushWorldEpisodes, AngledStartsPushTheBoxNoFasterThanTheRobot) {
  auto world = make_world();
  for (uint64_t seed = 5000; seed < 5400; ++seed) {
    world->reset(seed, Eigen::Vector2d(4.0, 2.0));
    double fastest = 0;
    for (int i = 0; i < 12; ++i) {
      world->set_command(0.8, 0.0);
      world->advance_by(0.05);
      fastest = std::max(fastest, std::hypot(world->object_state().vx, world->object_state().vy));
    }
    EXPECT_LT(fastest, 1.1) << "seed " << seed;
  }
}

// A world whose square trial, goal (2, 0), has been pushed straight at 0.5 m/s for `push_s`.
std::unique_ptr<PushWorld> pushed_straight(const PushWorldConfig& config, double push_s) {
  auto world = make_world(config);
  TrialParameters t = square_trial(*world);
  t.goal_xy_m = Eigen::Vector2d(2.0, 0.0);
  world->reset(t);
  for (double s = 0; s < push_s; s += 0.1) {
    world->set_command(0.5, 0.0);
    world->advance_by(0.1);
  }
  return world;
}

// Pushes straight for `push_s`, then stops and waits; returns the phase the episode ended in.
EpisodePhase push_then_stop(const PushWorldConfig& config, double push_s, double* end_s) {
  auto world = pushed_straight(config, push_s);
  for (int i = 0; i < 100 && !world->episode().ended(); ++i) {
    world->set_command(0.0, 0.0);
    world->advance_by(0.1);
  }
  *end_s = (world->episode().end_ns - world->episode().start_ns) * 1e-9;
  return world->episode().phase;
}

TEST(PushWorldEpisodes, StoppingNearTheGoalEndsThePushAsSuccess) {
  PushWorldConfig config;
  config.episode.success_radius_m = 1.0;
  config.episode.settle_s = 1.0;
  double end_s = 0;
  // The box starts at the origin: 2.4 s at 0.5 m/s leave it about 0.85 m short of (2, 0), inside the radius.
  EXPECT_EQ(push_then_stop(config, 2.4, &end_s), EpisodePhase::kSuccess);
  // The base ramps down after the last command, then must stand still settle_s.
  EXPECT_GT(end_s, 2.4 + 1.0);
  EXPECT_LT(end_s, 2.4 + 1.5);
}

TEST(PushWorldEpisodes, StoppingFarFromTheGoalEndsThePushAsStopped) {
  PushWorldConfig config;
  config.episode.settle_s = 1.0;
  double end_s = 0;
  EXPECT_EQ(push_then_stop(config, 0.5, &end_s), EpisodePhase::kStopped);
}

TEST(PushWorldEpisodes, TheControllersFinalCommandEndsThePushOnceTheRobotIsAtRest) {
  for (double push_s : {2.4, 0.5}) {
    auto world = pushed_straight(PushWorldConfig(), push_s);
    const int64_t final_command_ns = world->time_ns();
    world->end_push();
    EXPECT_EQ(world->episode().phase, EpisodePhase::kRunning);  // still moving: the base ramps down first
    world->advance_by(0.5);
    ASSERT_TRUE(world->episode().ended()) << "push " << push_s << " s";
    EXPECT_EQ(world->episode().phase, push_s > 2 ? EpisodePhase::kSuccess : EpisodePhase::kStopped)
        << world->episode().detail;
    EXPECT_EQ(world->episode().push_end_ns, final_command_ns);
    EXPECT_NE(world->episode().detail.find("the controller ended the push"), std::string::npos);
  }
}

TEST(PushWorldEpisodes, WaitingBeforeTheFirstMoveDoesNotEndThePush) {
  PushWorldConfig config;
  config.episode.settle_s = 0.5;
  config.episode.timeout_s = 2.0;
  auto world = make_world(config);
  world->reset(square_trial(*world));
  world->advance_by(1.5);  // never commanded: the controller is still starting up
  EXPECT_EQ(world->episode().phase, EpisodePhase::kRunning);
}

TEST(PushWorldDeterminism, SameSeedAndCommandsGiveBitIdenticalStates) {
  auto a = make_world(), b = make_world();
  a->reset(1234);
  b->reset(1234);
  for (int i = 0; i < 40; ++i) {
    const double v = 0.4 + 0.3 * std::sin(0.3 * i), w = 0.8 * std::cos(0.17 * i);
    a->set_command(v, w);
    b->set_command(v, w);
    for (int k = 0; k < 60; ++k) {
      a->step();
      b->step();
      const ObjectPlanarState oa = a->object_state(), ob = b->object_state();
      const RobotPlanarState ra = a->robot_state(), rb = b->robot_state();
      ASSERT_EQ(0, std::memcmp(&oa, &ob, sizeof(oa))) << "object differs at step " << a->step_count();
      ASSERT_EQ(0, std::memcmp(&ra, &rb, sizeof(ra))) << "robot differs at step " << a->step_count();
    }
  }
  // And a second trial in the same world repeats the first world's trial exactly.
  a->reset(99);
  auto c = make_world();
  c->reset(99);
  a->advance_by(0.5);
  c->advance_by(0.5);
  const ObjectPlanarState oa = a->object_state(), oc = c->object_state();
  EXPECT_EQ(0, std::memcmp(&oa, &oc, sizeof(oa)));
}

TEST(PushWorldDeterminism, DifferentSeedsDrawDifferentTrials) {
  auto world = make_world();
  const TrialParameters a = world->draw_trial(1, {5, 0}), b = world->draw_trial(2, {5, 0});
  EXPECT_NE(a.box_yaw_offset_rad, b.box_yaw_offset_rad);
  EXPECT_NE(a.ground_friction, b.ground_friction);
}

TEST(PushWorldCommands, NonFiniteCommandsAreRejectedAndNeverReachThePhysics) {
  auto world = make_world();
  world->reset(3);
  park_box_far_away(*world);
  world->set_command(0.5, 0.1);
  world->advance_by(0.3);
  EXPECT_EQ(world->set_command(std::nan(""), 0.0), CommandResult::kRejected);
  EXPECT_EQ(world->set_command(0.2, INFINITY), CommandResult::kRejected);
  EXPECT_EQ(world->set_command(-INFINITY, 0.0), CommandResult::kRejected);
  world->advance_by(0.2);
  const RobotPlanarState s = world->robot_state();
  EXPECT_TRUE(std::isfinite(s.x) && std::isfinite(s.v) && std::isfinite(s.w));
  EXPECT_NEAR(s.v, 0.5, 0.01);  // the last good command is still in force
  EXPECT_NEAR(s.w, 0.1, 0.01);
  EXPECT_EQ(world->set_command(0.3, -0.2), CommandResult::kAccepted);
  EXPECT_EQ(world->set_command(-1.5, 0.0), CommandResult::kClamped);
  EXPECT_DOUBLE_EQ(world->velocity_setpoint().x() <= 1.0 ? 1.0 : 0.0, 1.0);
}

TEST(PushWorldCommands, RobotStopsWhenCommandsStop) {
  auto world = make_world();
  world->reset(3);
  park_box_far_away(*world);
  world->set_command(0.8, 0.0);
  world->advance_by(0.45);  // within the 0.5 s timeout
  EXPECT_NEAR(world->velocity_setpoint().x(), 0.8, 1e-9);
  world->advance_by(0.5);   // timed out 0.5 s after the command; the ramp brings it down at 3 m/s^2
  EXPECT_LT(world->velocity_setpoint().x(), 0.8 - 0.1);
  world->advance_by(0.5);
  EXPECT_NEAR(world->robot_state().v, 0.0, 1e-3);
}

TEST(PushWorldFrames, PosesMatchPlanarStatesAndTheMujocoCamera) {
  auto world = make_world();
  world->reset(5);
  world->set_command(0.4, 0.3);
  world->advance_by(1.0);
  const RobotPlanarState r = world->robot_state();
  const ObjectPlanarState o = world->object_state();
  const Eigen::Isometry3d T_W_R = world->T_W_R(), T_W_O = world->T_W_O();
  EXPECT_NEAR(T_W_R.translation().x(), r.x, 1e-12);
  EXPECT_NEAR(T_W_R.translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(yaw_of(T_W_R.linear()), r.theta, 1e-9);
  EXPECT_NEAR(T_W_O.translation().y(), o.y, 1e-12);
  EXPECT_NEAR(T_W_O.translation().z(), 0.365 / 2, 2e-3);  // resting on the floor
  EXPECT_NEAR(yaw_of(T_W_O.linear()), o.theta, 1e-9);
  // The camera MuJoCo renders from (x right, y up, z back) equals T_W_R T_R_C (x right, y down, z forward).
  const Eigen::Isometry3d T_W_C = T_W_R * world->T_R_C();
  mjData* d = world->mujoco_data();
  const int cam = world->camera_id();
  Eigen::Matrix3d mj_axes;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) mj_axes(i, j) = d->cam_xmat[9 * cam + 3 * i + j];
  EXPECT_TRUE(T_W_C.translation().isApprox(Eigen::Vector3d(d->cam_xpos[3 * cam], d->cam_xpos[3 * cam + 1],
                                                           d->cam_xpos[3 * cam + 2]), 1e-9));
  EXPECT_TRUE(T_W_C.linear().col(0).isApprox(mj_axes.col(0), 1e-9));
  EXPECT_TRUE(T_W_C.linear().col(1).isApprox(-mj_axes.col(1), 1e-9));
  EXPECT_TRUE(T_W_C.linear().col(2).isApprox(-mj_axes.col(2), 1e-9));
  const camera::PinholeCamera k = world->intrinsics();
  EXPECT_NEAR(k.fx, 260.8335, 1e-3);
  EXPECT_NEAR(k.fy, 260.8335, 1e-3);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);  // (W - 1) / 2: pixel centres count from 0
  EXPECT_DOUBLE_EQ(k.cy, 179.5);
}

TEST(PushWorldTime, AdvanceToLandsOnGraphTimes) {
  auto world = make_world();
  world->reset(1);
  const int64_t t0 = world->time_ns();
  world->advance_to(t0 + 1'000'000'000 / 120);  // one 120 Hz pose period = 5 steps at 600 Hz
  EXPECT_EQ(world->time_ns() - t0, 8'333'333);
  world->advance_to(t0 + 1'000'000'000 / 15);
  EXPECT_EQ(world->time_ns() - t0, 66'666'667);
  world->advance_to(t0);  // never goes back
  EXPECT_EQ(world->time_ns() - t0, 66'666'667);
}

class PushWorldAssets : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs these tests in parallel, each writing its own assets.
    dir_ = std::filesystem::path(::testing::TempDir()) / ("pushflow_sim_assets_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void copy_shipped(const char* name) {
    std::filesystem::copy_file(pushflow::asset_path(name), dir_ / name, std::filesystem::copy_options::overwrite_existing);
  }
  Status create() {
    PushWorldConfig config;
    config.assets_dir = dir_.string();
    std::unique_ptr<PushWorld> world;
    return PushWorld::create(config, &world);
  }
  std::filesystem::path dir_;
};

TEST_F(PushWorldAssets, MissingTextureNamesThePath) {
  copy_shipped("obj_000001.ply");
  const Status s = create();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find((dir_ / "box_texture.png").string()), std::string::npos) << s.message();
}

TEST_F(PushWorldAssets, MissingModelNamesThePath) {
  copy_shipped("box_texture.png");
  const Status s = create();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find((dir_ / "obj_000001.ply").string()), std::string::npos) << s.message();
}

TEST_F(PushWorldAssets, TheModelFileSaysHowLargeTheBoxIs) {
  copy_shipped("box_texture.png");
  const Eigen::Vector3d size(0.40, 0.30, 0.25);
  const BoxMesh mesh = make_box_mesh(size, make_box_texture_layout(size));
  ASSERT_TRUE(write_box_ply(mesh, (dir_ / "obj_000001.ply").string(), "box_texture.png").ok());
  PushWorldConfig config;
  config.assets_dir = dir_.string();  // config.box.size_m still says 0.49 x 0.33 x 0.365: the model wins
  std::unique_ptr<PushWorld> world;
  const Status s = PushWorld::create(config, &world);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(world->config().box.size_m.isApprox(size, 1e-6)) << world->config().box.size_m.transpose();
  world->reset(1);
  for (int i = 0; i < 600; ++i) world->step();  // one second at rest: it settles on its own height
  EXPECT_NEAR(world->T_W_O().translation().z(), size.z() / 2, 2e-3);
}

TEST_F(PushWorldAssets, ShippedAssetsLoad) {
  copy_shipped("box_texture.png");
  copy_shipped("obj_000001.ply");
  const Status s = create();
  EXPECT_TRUE(s.ok()) << s.message();
}

TEST(PushWorldConfig, ValidationNamesTheBadField) {
  PushWorldConfig config;
  config.randomization.ground_friction_min = 0.8;
  config.randomization.ground_friction_max = 0.2;
  Status s = config.validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("ground friction"), std::string::npos) << s.message();
  config = PushWorldConfig();
  config.camera.width_px = 3;
  s = config.validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("camera size"), std::string::npos) << s.message();
  EXPECT_TRUE(PushWorldConfig().validate().ok());
}

TEST(PushWorldFrames, AMountErrorMovesTheRenderedCamera) {
  PushWorldConfig config;
  const Eigen::Isometry3d nominal = make_world(config)->T_R_C();
  config.camera.mount_error.translation() = Eigen::Vector3d(0.01, -0.012, 0.0125);
  config.camera.mount_error.linear() = Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  auto world = make_world(config);
  world->reset(5);
  const Eigen::Isometry3d T_R_C = world->T_R_C();
  EXPECT_TRUE(T_R_C.isApprox(nominal * config.camera.mount_error, 1e-12));
  // MuJoCo renders from there.
  const Eigen::Isometry3d T_W_C = world->T_W_R() * T_R_C;
  mjData* d = world->mujoco_data();
  const int cam = world->camera_id();
  EXPECT_TRUE(T_W_C.translation().isApprox(
      Eigen::Vector3d(d->cam_xpos[3 * cam], d->cam_xpos[3 * cam + 1], d->cam_xpos[3 * cam + 2]), 1e-9));
  EXPECT_NEAR(T_W_C.linear()(2, 2), -d->cam_xmat[9 * cam + 8], 1e-9);
  config.camera.mount_error.linear()(0, 0) = 2;  // no rotation
  EXPECT_FALSE(config.validate().ok());
}

TEST(PushWorldTrials, AStartGapBacksTheRobotOffAlongItsHeadingAndLeavesOtherDrawsAlone) {
  PushWorldConfig config;
  auto in_contact = make_world(config);
  config.randomization.start_gap_max_m = 1.0;
  auto backed_off = make_world(config);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    in_contact->reset(seed);
    backed_off->reset(seed);
    const TrialParameters &a = in_contact->trial(), &b = backed_off->trial();
    EXPECT_EQ(a.start_gap_m, 0.0);
    EXPECT_GE(b.start_gap_m, 0.0);
    EXPECT_LE(b.start_gap_m, 1.0);
    // The draws before it are those of the same seed without a gap.
    EXPECT_EQ(a.box_yaw_offset_rad, b.box_yaw_offset_rad);
    EXPECT_EQ(a.lateral_offset_m, b.lateral_offset_m);
    const RobotPlanarState ra = in_contact->robot_state(), rb = backed_off->robot_state();
    EXPECT_NEAR(ra.x - rb.x, b.start_gap_m * std::cos(ra.theta), 1e-9);
    EXPECT_NEAR(ra.y - rb.y, b.start_gap_m * std::sin(ra.theta), 1e-9);
    EXPECT_NEAR(backed_off->object_state().x, in_contact->object_state().x, 1e-12);
  }
  config.randomization.start_gap_max_m = 6;
  EXPECT_FALSE(config.validate().ok());
}

}  // namespace
}  // namespace pushflow::sim

namespace pushflow::sim {
namespace {

TEST(PushWorldClutter, ObjectsStayOffThePushLineAndAwayFromTheRobot) {
  PushWorldConfig config;
  ASSERT_TRUE(clutter_preset("unseen", &config.clutter));
  config.episode.goal_xy_m = {4, 2};
  std::unique_ptr<PushWorld> world;
  ASSERT_TRUE(PushWorld::create(config, &world).ok());
  const mjModel* m = world->mujoco_model();
  const Eigen::Vector2d a = config.episode.box_start_xy_m, b = config.episode.goal_xy_m;
  int placed = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    world->reset(seed);
    const mjData* d = world->mujoco_data();
    const Eigen::Vector2d robot(world->robot_state().x, world->robot_state().y);
    for (int body = 0; body < m->nbody; ++body) {
      const std::string name = mj_id2name(m, mjOBJ_BODY, body);
      if (name.rfind("clutter_", 0) != 0 || name.rfind("clutter_occluder", 0) == 0) continue;
      const Eigen::Vector2d p(d->xpos[3 * body], d->xpos[3 * body + 1]);
      if (d->xpos[3 * body + 2] < -1) continue;  // no place found this trial: hidden
      ++placed;
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double off_line = (p - (a + t * (b - a))).norm();
      if (name.rfind("clutter_wall", 0) == 0) {
        EXPECT_GT(off_line, config.clutter.region_m) << name << " seed " << seed;
      } else {
        EXPECT_GT(off_line, config.clutter.corridor_m) << name << " seed " << seed;
        EXPECT_LT(off_line, config.clutter.region_m + 0.01) << name << " seed " << seed;
        EXPECT_GT((p - robot).norm(), 1.5) << name << " seed " << seed;
      }
      // Seen, not felt: no clutter geom takes part in contacts.
      const int geom = m->body_geomadr[body];
      EXPECT_EQ(m->geom_contype[geom] | m->geom_conaffinity[geom], 0) << name;
    }
  }
  EXPECT_GT(placed, 20 * 10);  // nearly all of the 14 objects a trial find a place
}

TEST(PushWorldClutter, ABadClutterConfigIsRefusedNamingTheField) {
  PushWorldConfig config;
  config.clutter.walls = 5;
  EXPECT_NE(config.validate().message().find("clutter walls must be in [0, 4]"), std::string::npos);
  config.clutter.walls = 0;
  config.clutter.textures = "lab";
  EXPECT_NE(config.validate().message().find("clutter textures must be \"train\" or \"unseen\""), std::string::npos);
}

}  // namespace
}  // namespace pushflow::sim
