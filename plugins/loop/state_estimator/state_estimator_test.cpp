// Tests of the state estimator: the tracker's policy (warm-up, gating, restarts, time steps, angle wrap) on both
// filters, then the node itself driven through the SDK with a test-double context.

#include "pose_tracker.h"
#include "robot_lag_watch.h"
#include "robot_state_at.h"
#include "state_estimator_node.h"

#include <pushflow/planar_pose.h>
#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <sstream>

namespace pushflow::estimator {
namespace {

using filters::FilterKind;
using Eigen::Vector3d;

constexpr int64_t kNsPerS = 1'000'000'000;
int64_t ns(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

// A box sliding at constant world velocity while spinning; theta unwrapped.
struct ConstantMotion {
  Vector3d pose0 = Vector3d(1.0, -0.5, 0.2);
  Vector3d velocity = Vector3d(0.2, 0.1, 0.4);  // vx, vy, omega
  Vector3d pose_at(double t_s) const { return pose0 + velocity * t_s; }
};

// Noisy planar measurements of a motion, theta wrapped like a real pose estimator's.
class Measurements {
 public:
  Measurements(double position_std_m, double yaw_std_rad, uint32_t seed)
      : position_std_m_(position_std_m), yaw_std_rad_(yaw_std_rad), rng_(seed) {}
  Vector3d of(const Vector3d& truth) {
    return Vector3d(truth(0) + position_std_m_ * unit_(rng_), truth(1) + position_std_m_ * unit_(rng_),
                    wrap_angle(truth(2) + yaw_std_rad_ * unit_(rng_)));
  }

 private:
  double position_std_m_, yaw_std_rad_;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

PoseTrackerOptions options_for(FilterKind kind) {
  PoseTrackerOptions o;
  o.filter = kind;
  o.noise.position_std_m = 0.005;
  o.noise.yaw_std_rad = 0.01;
  o.noise.accel_std_mps2 = 0.05;
  o.noise.angular_accel_std_radps2 = 0.05;
  return o;
}

class EachFilter : public ::testing::TestWithParam<FilterKind> {};

TEST_P(EachFilter, RecoversConstantLinearAndAngularVelocity) {
  PoseTracker tracker(options_for(GetParam()));
  const ConstantMotion motion;
  Measurements measure(0.005, 0.01, 11);
  const double dt = 1.0 / 15.0;
  for (int k = 0; k <= 150; ++k) tracker.add_measurement(ns(k * dt), measure.of(motion.pose_at(k * dt)));
  ASSERT_TRUE(tracker.ready());
  const filters::PlanarMotion m = tracker.estimate();
  EXPECT_NEAR(m.velocity(0), 0.2, 0.03);
  EXPECT_NEAR(m.velocity(1), 0.1, 0.03);
  EXPECT_NEAR(m.velocity(2), 0.4, 0.05);
  EXPECT_EQ(tracker.counters().restarts, 0);
}

TEST_P(EachFilter, WarmupHoldsBackTheFirstEstimates) {
  // The default noise model (1 cm, 0.03 rad) at a vision rate of 8 Hz.
  PoseTrackerOptions options;
  options.filter = GetParam();
  ASSERT_EQ(options.warmup_count, 6);
  PoseTracker tracker(options);
  const ConstantMotion motion;
  Measurements measure(0.01, 0.03, 12);
  int first_ready = -1;
  for (int k = 0; k < 40 && first_ready < 0; ++k) {
    tracker.add_measurement(ns(k / 8.0), measure.of(motion.pose_at(k / 8.0)));
    if (tracker.ready()) first_ready = k;
  }
  // Measurement 0 starts the track and gives no velocity; 6 consistent updates need at least measurements 1..6.
  ASSERT_GE(first_ready, 0) << "never became ready";
  EXPECT_GE(first_ready, 6);
  EXPECT_LE(first_ready, 12) << "warm-up much longer than the velocity needs to settle";
}

// Runs a box at rest through a tracker at rate_hz; returns the index of the first ready measurement (-1: never)
// and the linear velocity std then and at the end.
struct WarmupRun {
  int first_ready = -1;
  double velocity_std_at_ready = 0.0;
  double velocity_std_at_end = 0.0;
};
WarmupRun warm_up(const PoseTrackerOptions& options, double rate_hz, int count) {
  PoseTracker tracker(options);
  Measurements measure(options.noise.position_std_m, options.noise.yaw_std_rad, 13);
  WarmupRun run;
  for (int k = 0; k < count; ++k) {
    tracker.add_measurement(ns(k / rate_hz), measure.of(Vector3d(0, 0, 0)));
    const double velocity_std = std::sqrt(tracker.estimate().velocity_covariance(0, 0));
    if (tracker.ready() && run.first_ready < 0) {
      run.first_ready = k;
      run.velocity_std_at_ready = velocity_std;
    }
    run.velocity_std_at_end = velocity_std;
  }
  return run;
}

TEST_P(EachFilter, WarmupWaitsForTheVelocityToSettle) {
  // At 120 Hz, six updates span 50 ms: far too short for 1 cm noise to pin down a velocity, so the settling
  // criterion, not the count, decides.
  PoseTrackerOptions options = options_for(GetParam());
  options.noise.position_std_m = 0.01;
  const WarmupRun run = warm_up(options, 120.0, 600);
  ASSERT_GE(run.first_ready, 0) << "never became ready";
  EXPECT_GT(run.first_ready, 12);
  EXPECT_LT(run.velocity_std_at_ready, 2.0 * run.velocity_std_at_end) << "ready before the velocity settled";
}

TEST_P(EachFilter, WarmupEndsWhateverTheNoiseModel) {
  // The settling criterion is relative, so a noisy model (whose steady velocity std is large) still gets ready,
  // at vision rates and at MoCap rates.
  for (double accel_std : {0.05, 0.5, 2.0}) {
    for (double rate_hz : {5.0, 120.0}) {
      PoseTrackerOptions options = options_for(GetParam());
      options.noise.accel_std_mps2 = accel_std;
      options.noise.angular_accel_std_radps2 = accel_std;
      options.settled_velocity_std_mps = 10.0;
      options.settled_omega_std_radps = 10.0;
      const WarmupRun run = warm_up(options, rate_hz, 200);
      EXPECT_GE(run.first_ready, 0) << "accel " << accel_std << " at " << rate_hz << " Hz never became ready";
    }
  }
}

TEST_P(EachFilter, NoWarmupMeansReadyAtOnce) {
  PoseTrackerOptions options = options_for(GetParam());
  options.warmup_count = 0;
  PoseTracker tracker(options);
  EXPECT_EQ(tracker.add_measurement(0, Vector3d(0, 0, 0)), MeasurementOutcome::kStarted);
  EXPECT_TRUE(tracker.ready());
}

// A tracker that has settled on a box at rest at the origin.
PoseTracker settled_tracker(FilterKind kind, int64_t* t_ns) {
  PoseTracker tracker(options_for(kind));
  Measurements measure(0.005, 0.01, 14);
  for (int k = 0; k < 60; ++k) tracker.add_measurement(*t_ns = ns(k / 15.0), measure.of(Vector3d(0, 0, 0)));
  return tracker;
}

TEST_P(EachFilter, RejectsAnOutlierAndKeepsThePrediction) {
  int64_t t = 0;
  PoseTracker tracker = settled_tracker(GetParam(), &t);
  ASSERT_TRUE(tracker.ready());
  const double dt_ns = kNsPerS / 15;
  EXPECT_EQ(tracker.add_measurement(t += dt_ns, Vector3d(0.3, 0.0, 0.0)), MeasurementOutcome::kRejectedOutlier);
  EXPECT_GT(tracker.last_gate_distance(), tracker.options().gate_chi2);
  EXPECT_EQ(tracker.counters().rejected_outliers, 1);
  EXPECT_NEAR(tracker.estimate().pose(0), 0.0, 0.01) << "the outlier leaked into the estimate";
  EXPECT_LT(tracker.estimate().velocity.norm(), 0.05);
  EXPECT_TRUE(tracker.ready()) << "a lone outlier must not drop a settled track";
  // A yaw flip (a pose estimator's symmetric ambiguity) is an outlier too.
  EXPECT_EQ(tracker.add_measurement(t += dt_ns, Vector3d(0.0, 0.0, M_PI)), MeasurementOutcome::kRejectedOutlier);
  EXPECT_EQ(tracker.add_measurement(t += dt_ns, Vector3d(0.001, 0.0, 0.0)), MeasurementOutcome::kAccepted);
}

TEST_P(EachFilter, RestartsAfterTooManyConsecutiveOutliers) {
  int64_t t = 0;
  PoseTracker tracker = settled_tracker(GetParam(), &t);
  const int64_t limit = tracker.options().max_consecutive_rejections;
  // The box really is elsewhere now (e.g. the track was wrong): after `limit` rejections the track restarts there.
  for (int64_t k = 1; k < limit; ++k) {
    EXPECT_EQ(tracker.add_measurement(t += kNsPerS / 15, Vector3d(1.0, 1.0, 0.0)),
              MeasurementOutcome::kRejectedOutlier);
  }
  EXPECT_EQ(tracker.add_measurement(t += kNsPerS / 15, Vector3d(1.0, 1.0, 0.0)),
            MeasurementOutcome::kRestartedAfterRejections);
  EXPECT_FALSE(tracker.ready());
  EXPECT_EQ(tracker.counters().restarts, 1);
  EXPECT_NEAR(tracker.estimate().pose(0), 1.0, 1e-12);
  EXPECT_EQ(tracker.estimate().velocity, Vector3d::Zero());
}

TEST_P(EachFilter, AnOutlierDuringWarmupRestartsTheTrackAtOnce) {
  PoseTracker tracker(options_for(GetParam()));
  tracker.add_measurement(0, Vector3d(0, 0, 0));
  tracker.add_measurement(ns(1 / 15.0), Vector3d(0.001, 0, 0));
  ASSERT_FALSE(tracker.ready());
  EXPECT_EQ(tracker.add_measurement(ns(2 / 15.0), Vector3d(0.5, 0, 0)), MeasurementOutcome::kRestartedDuringWarmup);
  EXPECT_EQ(tracker.counters().rejected_outliers, 1);
  EXPECT_EQ(tracker.estimate().pose(0), 0.5);
  EXPECT_EQ(tracker.estimate().velocity, Vector3d::Zero());
}

TEST_P(EachFilter, SkipsOutOfOrderAndDuplicateStamps) {
  int64_t t = 0;
  PoseTracker tracker = settled_tracker(GetParam(), &t);
  const filters::PlanarMotion before = tracker.estimate();
  EXPECT_EQ(tracker.add_measurement(t - kNsPerS / 30, Vector3d(0.01, 0, 0)), MeasurementOutcome::kSkippedOutOfOrder);
  EXPECT_EQ(tracker.add_measurement(t, Vector3d(0.01, 0, 0)), MeasurementOutcome::kSkippedTooClose);
  EXPECT_EQ(tracker.add_measurement(t + 1000, Vector3d(0.01, 0, 0)), MeasurementOutcome::kSkippedTooClose);
  EXPECT_FALSE(has_estimate_at_measurement(MeasurementOutcome::kSkippedOutOfOrder));
  EXPECT_EQ(tracker.counters().skipped, 3);
  EXPECT_EQ(tracker.last_stamp_ns(), t);
  const filters::PlanarMotion after = tracker.estimate();
  EXPECT_EQ(after.pose, before.pose);
  EXPECT_EQ(after.velocity, before.velocity);
  EXPECT_TRUE(after.velocity_covariance.allFinite());
  // The track goes on from the last good time.
  EXPECT_EQ(tracker.add_measurement(t + kNsPerS / 15, Vector3d(0.0, 0, 0)), MeasurementOutcome::kAccepted);
}

TEST_P(EachFilter, RestartsAfterALongGap) {
  int64_t t = 0;
  PoseTracker tracker = settled_tracker(GetParam(), &t);
  EXPECT_EQ(tracker.add_measurement(t + 5 * kNsPerS, Vector3d(0.5, 0, 0)), MeasurementOutcome::kRestartedAfterGap);
  EXPECT_FALSE(tracker.ready());
}

TEST_P(EachFilter, RejectsMalformedMeasurements) {
  int64_t t = 0;
  PoseTracker tracker = settled_tracker(GetParam(), &t);
  const Vector3d pose_before = tracker.estimate().pose;
  EXPECT_EQ(tracker.add_measurement(t + kNsPerS / 15, Vector3d(NAN, 0, 0)), MeasurementOutcome::kRejectedMalformed);
  EXPECT_EQ(tracker.add_measurement(t + kNsPerS / 15, Vector3d(0, INFINITY, 0)),
            MeasurementOutcome::kRejectedMalformed);
  EXPECT_EQ(tracker.counters().malformed, 2);
  EXPECT_EQ(tracker.estimate().pose, pose_before);
  EXPECT_TRUE(tracker.ready());
}

TEST_P(EachFilter, FollowsTheHeadingAcrossPlusMinusPi) {
  // Spinning at 1.5 rad/s for 6 s wraps theta about 3 times; a wrong wrap anywhere would be a 2 pi innovation,
  // i.e. an outlier, so none may be rejected.
  PoseTracker tracker(options_for(GetParam()));
  ConstantMotion motion;
  motion.pose0 = Vector3d(0, 0, 3.0);
  motion.velocity = Vector3d(0.05, 0.0, 1.5);
  Measurements measure(0.005, 0.01, 15);
  for (int k = 0; k <= 90; ++k) tracker.add_measurement(ns(k / 15.0), measure.of(motion.pose_at(k / 15.0)));
  EXPECT_EQ(tracker.counters().rejected_outliers, 0);
  EXPECT_EQ(tracker.counters().restarts, 0);
  const filters::PlanarMotion m = tracker.estimate();
  EXPECT_NEAR(m.velocity(2), 1.5, 0.05);
  EXPECT_GE(m.pose(2), -M_PI);
  EXPECT_LT(m.pose(2), M_PI);
  EXPECT_NEAR(wrap_angle(m.pose(2) - motion.pose_at(6.0)(2)), 0.0, 0.03);
}

TEST_P(EachFilter, BadFirstEstimateNeverBecomesAReadyExtremeVelocity) {
  // The thesis' start-up failure: the first pose estimates are off, and the velocities that follow are extreme.
  // Here the first estimate is 10 cm off a box at rest (inside the young track's wide gate, so it is fused), and
  // the first ones after it are noisy: no estimate that is ready may carry a large velocity.
  auto run = [](PoseTrackerOptions options, double* max_ready_speed_mps) {
    PoseTracker tracker(options);
    Measurements measure(0.005, 0.01, 16);
    tracker.add_measurement(0, Vector3d(0.1, 0.0, 0.0));
    *max_ready_speed_mps = 0.0;
    for (int k = 1; k < 60; ++k) {
      tracker.add_measurement(ns(k / 15.0), measure.of(Vector3d(0, 0, 0)));
      if (tracker.ready())
        *max_ready_speed_mps = std::max(*max_ready_speed_mps, tracker.estimate().velocity.head<2>().norm());
    }
    return tracker.ready();
  };
  double gated_speed = 0.0, ungated_speed = 0.0;
  EXPECT_TRUE(run(options_for(GetParam()), &gated_speed));
  EXPECT_LT(gated_speed, 0.1);
  // Without the warm-up gate the same data does leave the node with a start-up velocity of about 1 m/s.
  PoseTrackerOptions ungated = options_for(GetParam());
  ungated.warmup_count = 0;
  run(ungated, &ungated_speed);
  EXPECT_GT(ungated_speed, 0.5);
}

TEST_P(EachFilter, ImplausibleSpeedRestartsTheTrack) {
  PoseTrackerOptions options = options_for(GetParam());
  options.gate_chi2 = 1e9;  // gating off: only the plausibility check stands
  options.max_speed_mps = 1.0;
  PoseTracker tracker(options);
  tracker.add_measurement(0, Vector3d(0, 0, 0));
  EXPECT_EQ(tracker.add_measurement(ns(0.05), Vector3d(0.5, 0, 0)), MeasurementOutcome::kRestartedImplausible);
  EXPECT_LT(tracker.estimate().velocity.norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Filters, EachFilter, ::testing::Values(FilterKind::kConstantVelocityKf,
                                                               FilterKind::kBodyVelocityUkf),
                         [](const auto& info) {
                           return info.param == FilterKind::kConstantVelocityKf ? std::string("Kf")
                                                                                : std::string("Ukf");
                         });

TEST(RobotStateAt, AdvancesAlongTheUnicycleArc) {
  msg::RobotState robot;
  robot.set_x(1.0);
  robot.set_y(2.0);
  robot.set_theta(M_PI / 2);
  robot.set_v(0.5);
  robot.set_w(1.0);
  // A quarter turn takes pi/2 s: the robot heading +y turning left ends heading -x, 0.5 m left of its start circle.
  const msg::RobotState later = robot_state_at(robot, 0, ns(M_PI / 2), 2.0);
  EXPECT_NEAR(later.x(), 1.0 - 0.5, 1e-9);
  EXPECT_NEAR(later.y(), 2.0 + 0.5, 1e-9);
  EXPECT_NEAR(wrap_angle(later.theta() - M_PI), 0.0, 1e-9);
  EXPECT_EQ(later.header().stamp_ns(), ns(M_PI / 2));
  EXPECT_EQ(later.v(), 0.5);
  // Newer than the target, or older than the extrapolation limit: unchanged.
  EXPECT_EQ(robot_state_at(robot, 100, 50, 2.0).x(), 1.0);
  EXPECT_EQ(robot_state_at(robot, 0, ns(3.0), 2.0).x(), 1.0);
}

// ---------------------------------------------------------------------------------------------------------------
// The watch on the robot state's lag.

RobotLagWatchOptions lag_options() {
  RobotLagWatchOptions o;
  o.max_lag_s = 0.05;
  o.warn_after_s = 1.0;
  o.timeout_s = 2.0;
  return o;
}

TEST(RobotLagWatch, ASteadyLagWarnsOnceThenStopsOnce) {
  RobotLagWatch watch(lag_options());
  std::vector<std::pair<double, LagVerdict>> verdicts;  // the measurement time of each verdict but kFine
  for (int k = 0; k <= 120 * 4; ++k) {
    const double t = k / 120.0;
    const LagVerdict v = watch.add(ns(t + 0.15), ns(t));
    if (v != LagVerdict::kFine) verdicts.emplace_back(t, v);
  }
  ASSERT_EQ(verdicts.size(), 2u);
  EXPECT_EQ(verdicts[0].second, LagVerdict::kWarn);
  EXPECT_NEAR(verdicts[0].first, 1.0, 1.0 / 120);
  EXPECT_EQ(verdicts[1].second, LagVerdict::kStop);
  EXPECT_NEAR(verdicts[1].first, 2.0, 1.0 / 120);
  EXPECT_NEAR(watch.stretch_median_lag_s(), 0.15, 1e-9);
  EXPECT_EQ(watch.stretch_median_of(), RobotLagWatch::kRecentLags);
  EXPECT_TRUE(watch.robot_advanced_in_stretch());
  EXPECT_NEAR(*watch.run_median_lag_s(), 0.15, 1e-9);
}

TEST(RobotLagWatch, AFreshSampleEndsTheStretch) {
  RobotLagWatch watch(lag_options());
  // 1.9 s of lagging measurements, one fresh one, 1.9 s more: never 2 s in a row.
  double t = 0;
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < 228; ++k, t += 1.0 / 120) EXPECT_NE(watch.add(ns(t + 0.15), ns(t)), LagVerdict::kStop);
    EXPECT_NEAR(watch.stretch_s(), 227.0 / 120, 1e-6);
    EXPECT_EQ(watch.add(ns(t), ns(t)), LagVerdict::kFine);
    EXPECT_EQ(watch.stretch_count(), 0);
    EXPECT_EQ(watch.stretch_s(), 0.0);
    t += 1.0 / 120;
  }
}

TEST(RobotLagWatch, NeedsSeveralMeasurementsAndAStretchOfTime) {
  RobotLagWatchOptions o = lag_options();
  o.min_measurements = 5;
  RobotLagWatch watch(o);
  // Three measurements 1.5 s apart, all lagging: 3 s, but too few to call it an offset.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(watch.add(ns(1.5 * k + 0.15), ns(1.5 * k)), LagVerdict::kFine);
  EXPECT_EQ(watch.add(ns(4.65), ns(4.5)), LagVerdict::kFine);
  EXPECT_EQ(watch.add(ns(4.75), ns(4.6)), LagVerdict::kStop);  // the fifth
}

TEST(RobotLagWatch, ARobotStreamThatStoppedIsToldApart) {
  RobotLagWatch watch(lag_options());
  for (int k = 0; k < 120; ++k) watch.add(ns(k / 120.0), ns(k / 120.0));
  LagVerdict v = LagVerdict::kFine;
  for (int k = 120; k < 600 && v != LagVerdict::kStop; ++k) v = watch.add(ns(k / 120.0), ns(119 / 120.0));
  EXPECT_EQ(v, LagVerdict::kStop);
  EXPECT_FALSE(watch.robot_advanced_in_stretch());
}

TEST(RobotLagWatch, TimeoutZeroWarnsButNeverStops) {
  RobotLagWatchOptions o = lag_options();
  o.timeout_s = 0;
  RobotLagWatch watch(o);
  int warnings = 0;
  for (int k = 0; k < 120 * 10; ++k) {
    const LagVerdict v = watch.add(ns(k / 120.0 + 0.15), ns(k / 120.0));
    EXPECT_NE(v, LagVerdict::kStop);
    warnings += v == LagVerdict::kWarn;
  }
  EXPECT_EQ(warnings, 1);
}

TEST(RobotLagWatch, TheRunMedianSurvivesThinning) {
  RobotLagWatch watch(lag_options());
  // 20000 measurements (past the 4096 kept): lags cycle 0..9 ms, so the median is 4.5 ms whatever the thinning.
  for (int k = 0; k < 20000; ++k) watch.add(ns(k * 0.01) + 1'000'000 * (k % 10), ns(k * 0.01));
  ASSERT_TRUE(watch.run_median_lag_s().has_value());
  EXPECT_NEAR(*watch.run_median_lag_s(), 0.0045, 0.0006);
  EXPECT_FALSE(RobotLagWatch(lag_options()).run_median_lag_s().has_value());
}

// ---------------------------------------------------------------------------------------------------------------
// The node through its SDK interface.

// The SDK's test double of the executor's context, with the node's log kept as text ("<level> <message>" lines)
// so that tests can check what is logged at which level.
class LogCapturingContext : public pushflow::testing::FakeProcessContext {
 public:
  explicit LogCapturingContext(Node& node) : FakeProcessContext(node, "estimator") {}
  std::string logged_text() const { return log_text(); }
  std::vector<std::pair<int64_t, const msg::PushState*>> states() const { return outputs<msg::PushState>("state"); }
};

msg::Pose pose_msg(const Vector3d& planar, int64_t stamp_ns) {
  msg::Pose p;
  p.mutable_header()->set_stamp_ns(stamp_ns);
  p.mutable_header()->set_frame_id("world");
  p.set_child_frame_id("object");
  p.mutable_position()->set_x(planar(0));
  p.mutable_position()->set_y(planar(1));
  p.mutable_position()->set_z(0.1825);
  p.mutable_orientation()->set_w(std::cos(planar(2) / 2));
  p.mutable_orientation()->set_z(std::sin(planar(2) / 2));
  return p;
}

msg::RobotState robot_msg(double t_s, int64_t stamp_ns) {
  msg::RobotState r;
  r.mutable_header()->set_stamp_ns(stamp_ns);
  r.set_x(0.5 * t_s);  // driving along x at 0.5 m/s
  r.set_y(0.0);
  r.set_theta(0.0);
  r.set_v(0.5);
  r.set_w(0.0);
  return r;
}

// Fires the node on one measurement at t_s, with the robot sample of a 120 Hz stream at or before it (what the
// LATEST_BEFORE policy hands over). Returns the emitted state, or null when there was none.
const msg::PushState* fire(StateEstimatorNode& node, LogCapturingContext& ctx, const msg::Pose& pose, double t_s) {
  const int64_t stamp = ns(t_s);
  const int64_t robot_stamp = ns(std::floor(t_s * 120.0) / 120.0);
  ctx.set_stamp_ns(stamp);
  ctx.set_input("object_pose", pose, stamp);
  ctx.set_input("robot_state", robot_msg(1e-9 * robot_stamp, robot_stamp), robot_stamp);
  const size_t emitted_before = ctx.states().size();
  EXPECT_TRUE(ctx.fire(node).ok());
  if (ctx.states().size() == emitted_before) return nullptr;
  return ctx.states().back().second;
}

class StateEstimatorNodeTest : public ::testing::Test {
 protected:
  const msg::PushState* fire(LogCapturingContext& ctx, const msg::Pose& pose, double t_s) {
    return estimator::fire(node_, ctx, pose, t_s);
  }
  StateEstimatorNode node_;
};

TEST_F(StateEstimatorNodeTest, DeclaresItsPortsAndParameters) {
  const NodeContract& c = node_.contract();
  ASSERT_NE(c.find_input("object_pose"), nullptr);
  EXPECT_EQ(c.find_input("object_pose")->type.name, "pushflow.msg.Pose");
  ASSERT_NE(c.find_input("episode"), nullptr);
  EXPECT_FALSE(c.find_input("episode")->required);
  ASSERT_NE(c.find_input("track"), nullptr);
  EXPECT_FALSE(c.find_input("track")->required);
  EXPECT_EQ(c.find_input("track")->wiring.policy, InputPolicy::kLatestBefore);
  ASSERT_NE(c.find_input("robot_state"), nullptr);
  EXPECT_EQ(c.find_input("robot_state")->type.name, "pushflow.msg.RobotState");
  EXPECT_EQ(c.find_input("robot_state")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_EQ(c.find_input("episode")->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_EQ(c.find_input("object_pose")->wiring.policy, InputPolicy::kExact);
  ASSERT_NE(c.find_output("state"), nullptr);
  EXPECT_EQ(c.find_output("state")->type.name, "pushflow.msg.PushState");
  EXPECT_FALSE(c.is_source);
  const ParamSpec* filter = c.find_param("filter");
  ASSERT_NE(filter, nullptr);
  EXPECT_EQ(filter->choices, (std::vector<std::string>{"kf", "ukf"}));
  for (const char* name : {"accel_std_mps2", "position_std_m", "yaw_std_rad", "gate_chi2", "warmup_count",
                           "max_consecutive_rejections"}) {
    EXPECT_NE(c.find_param(name), nullptr) << name;
  }
  EXPECT_EQ(std::get<int64_t>(c.find_param("warmup_count")->default_value), 6);
  // Every default satisfies its own range.
  for (const ParamSpec& p : c.params) {
    if (const double* d = std::get_if<double>(&p.default_value)) {
      EXPECT_GE(*d, p.range.min) << p.name;
      EXPECT_LE(*d, p.range.max) << p.name;
    }
    if (const int64_t* i = std::get_if<int64_t>(&p.default_value)) {
      EXPECT_GE(*i, p.range.min) << p.name;
      EXPECT_LE(*i, p.range.max) << p.name;
    }
  }
}

TEST_F(StateEstimatorNodeTest, EmitsZeroVelocitiesUntilReadyThenTheObjectsMotion) {
  for (const char* filter : {"kf", "ukf"}) {
    SCOPED_TRACE(filter);
    StateEstimatorNode node;
    LogCapturingContext ctx(node);
    ctx.set_param("filter", std::string(filter));
    ctx.set_param("position_std_m", 0.005);
    ctx.set_param("yaw_std_rad", 0.01);
    ctx.set_param("accel_std_mps2", 0.05);  // the motion is constant: trust the model
    ctx.set_param("angular_accel_std_radps2", 0.05);
    ASSERT_TRUE(node.open(ctx).ok());

    const ConstantMotion motion;
    Measurements measure(0.005, 0.01, 21);
    int not_ready = 0;
    const msg::PushState* last = nullptr;
    for (int k = 0; k < 75; ++k) {
      const double t = 0.013 + k / 15.0;  // not on the robot's 120 Hz grid, so the robot is extrapolated
      last = estimator::fire(node, ctx, pose_msg(measure.of(motion.pose_at(t)), ns(t)), t);
      ASSERT_NE(last, nullptr) << "measurement " << k << " produced no state";
      EXPECT_EQ(last->header().stamp_ns(), ns(t));
      EXPECT_EQ(ctx.states().back().first, ns(t));
      if (!last->ready()) {
        ++not_ready;
        EXPECT_EQ(last->object().vx(), 0.0);
        EXPECT_EQ(last->object().vy(), 0.0);
        EXPECT_EQ(last->object().omega(), 0.0);
      }
      // The robot part is the 120 Hz sample moved forward to the measurement time.
      EXPECT_NEAR(last->robot().x(), 0.5 * t, 1e-9);
      EXPECT_EQ(last->robot().v(), 0.5);
    }
    EXPECT_GE(not_ready, 7) << "the warm-up gate let estimates out early";
    EXPECT_TRUE(last->ready());
    EXPECT_NEAR(last->object().vx(), 0.2, 0.03);
    EXPECT_NEAR(last->object().vy(), 0.1, 0.03);
    EXPECT_NEAR(last->object().omega(), 0.4, 0.05);
    EXPECT_EQ(last->header().frame_id(), "world");
    EXPECT_TRUE(node.close(ctx).ok());
    EXPECT_NE(ctx.logged_text().find("74 measurements accepted"), std::string::npos) << ctx.logged_text();
    EXPECT_NEAR(ctx.metrics().at("time_to_ready_s"), not_ready / 15.0, 1e-6);
    EXPECT_EQ(ctx.metrics().at("outliers_rejected"), 0.0);
  }
}

TEST_F(StateEstimatorNodeTest, ANewEpisodeRestartsTheWarmup) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  msg::EpisodeEvent start;
  start.set_kind(msg::EpisodeEvent::START);
  ctx.set_input("episode", start, 0);
  const msg::PushState* state = nullptr;
  for (int k = 0; k < 40; ++k) state = fire(ctx, pose_msg(Vector3d(0.02 * k, 0, 0), ns(k / 8.0)), k / 8.0);
  ASSERT_TRUE(state->ready());

  // The next trial: the box is elsewhere and the world says so. No outlier rejections: the track starts afresh.
  ctx.set_input("episode", start, ns(5.0));
  state = fire(ctx, pose_msg(Vector3d(3.0, 1.0, 0.5), ns(5.0)), 5.0);
  ASSERT_NE(state, nullptr);
  EXPECT_FALSE(state->ready());
  EXPECT_EQ(state->object().x(), 3.0);
  EXPECT_EQ(state->object().vx(), 0.0);
  EXPECT_NE(ctx.logged_text().find("episode started at 5000000000 ns: track reset"), std::string::npos);
  // The same START seen again by a later firing (LATEST_BEFORE holds it) does not reset again: one restart in all
  // (the START before the first track resets nothing).
  state = fire(ctx, pose_msg(Vector3d(3.0, 1.0, 0.5), ns(5.125)), 5.125);
  ASSERT_NE(state, nullptr);
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_NE(ctx.logged_text().find("0 outliers rejected, 1 restarts"), std::string::npos) << ctx.logged_text();
}

// Track 1: the box at 0.16 m/s along x for 5 s (poses at 8 Hz, up to x = 0.78 m at 4.875 s), until the estimate is
// ready; then the number of track 2 at t_s (callers wrap it in ASSERT_NO_FATAL_FAILURE).
void warm_up_track_one_then_start_track_two(StateEstimatorNode& node, LogCapturingContext& ctx, double t_s) {
  ASSERT_TRUE(node.open(ctx).ok());
  msg::Scalar track;
  track.set_value(1);
  ctx.set_input("track", track, 0);
  const msg::PushState* state = nullptr;
  for (int k = 0; k < 40; ++k) state = fire(node, ctx, pose_msg(Vector3d(0.02 * k, 0, 0), ns(k / 8.0)), k / 8.0);
  ASSERT_TRUE(state->ready());
  track.set_value(2);
  ctx.set_input("track", track, ns(t_s));
}

// The track plugin's new track number with the box found again 1.5 m away restarts the filter at that pose at once:
// no velocities carried over; the number held for later poses restarts nothing more.
TEST_F(StateEstimatorNodeTest, ANewTrackElsewhereRestartsTheFilterAtItsFirstPose) {
  LogCapturingContext ctx(node_);
  ASSERT_NO_FATAL_FAILURE(warm_up_track_one_then_start_track_two(node_, ctx, 5.3));
  const msg::PushState* state = fire(ctx, pose_msg(Vector3d(2.3, 0.5, 0.2), ns(5.3)), 5.3);
  ASSERT_NE(state, nullptr);
  EXPECT_FALSE(state->ready());
  EXPECT_EQ(state->object().x(), 2.3);
  EXPECT_EQ(state->object().vx(), 0.0);
  EXPECT_NE(ctx.logged_text().find("track 2 from 5300000000 ns: the box is not where the filter has it; filter "
                                    "restarted"),
            std::string::npos)
      << ctx.logged_text();
  ASSERT_NE(fire(ctx, pose_msg(Vector3d(2.32, 0.5, 0.2), ns(5.4)), 5.4), nullptr);
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_NE(ctx.logged_text().find("1 outliers rejected, 1 restarts"), std::string::npos) << ctx.logged_text();
}

// A new track whose first pose is where the filter has the box (a short loss) continues the filter: still ready,
// with its velocity, so the loop resumes at once.
TEST_F(StateEstimatorNodeTest, ANewTrackWhereTheFilterHasTheBoxContinuesIt) {
  LogCapturingContext ctx(node_);
  // 0.5 s after the last pose, the box 0.08 m on at 0.16 m/s: where the filter predicts it.
  ASSERT_NO_FATAL_FAILURE(warm_up_track_one_then_start_track_two(node_, ctx, 5.375));
  const msg::PushState* state = fire(ctx, pose_msg(Vector3d(0.78 + 0.08, 0, 0), ns(5.375)), 5.375);
  ASSERT_NE(state, nullptr);
  EXPECT_TRUE(state->ready());
  EXPECT_NEAR(state->object().vx(), 0.16, 0.02);
  EXPECT_EQ(ctx.logged_text().find("filter restarted"), std::string::npos) << ctx.logged_text();
}

TEST_F(StateEstimatorNodeTest, MalformedPoseIsDroppedWithAWarning) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  ASSERT_NE(fire(ctx, pose_msg(Vector3d(0, 0, 0), 0), 0.0), nullptr);
  msg::Pose nan_pose = pose_msg(Vector3d(NAN, 0, 0), ns(0.1));
  EXPECT_EQ(fire(ctx, nan_pose, 0.1), nullptr);
  msg::Pose no_rotation = pose_msg(Vector3d(0, 0, 0), ns(0.2));
  no_rotation.mutable_orientation()->set_w(0.0);
  no_rotation.mutable_orientation()->set_z(0.0);
  EXPECT_EQ(fire(ctx, no_rotation, 0.2), nullptr);
  EXPECT_NE(ctx.logged_text().find("warning object_pose at 100000000 ns is malformed"), std::string::npos) << ctx.logged_text();
  EXPECT_NE(ctx.logged_text().find("warning object_pose at 200000000 ns is malformed"), std::string::npos) << ctx.logged_text();
  // The track is intact.
  EXPECT_NE(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(0.3)), 0.3), nullptr);
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("malformed_poses"), 2.0);
}

TEST_F(StateEstimatorNodeTest, ANonFiniteHeightIsMalformedToo) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  ASSERT_NE(fire(ctx, pose_msg(Vector3d(0, 0, 0), 0), 0.0), nullptr);
  msg::Pose nan_height = pose_msg(Vector3d(0, 0, 0), ns(0.1));
  nan_height.mutable_position()->set_z(NAN);
  EXPECT_EQ(fire(ctx, nan_height, 0.1), nullptr);
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("malformed_poses"), 1.0);
}

TEST_F(StateEstimatorNodeTest, SkippedPosesAndStatesWithoutARobotStateAreCounted) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  ASSERT_NE(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(1.0)), 1.0), nullptr);
  EXPECT_EQ(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(0.9)), 0.9), nullptr);  // out of order
  EXPECT_EQ(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(1.0)), 1.0), nullptr);  // a duplicate
  ctx.set_stamp_ns(ns(1.1));
  ctx.set_input("object_pose", pose_msg(Vector3d(0, 0, 0), ns(1.1)), ns(1.1));
  ctx.clear_input("robot_state");
  ASSERT_TRUE(ctx.fire(node_).ok());
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("skipped_poses"), 2.0);
  EXPECT_EQ(ctx.metrics().at("states_without_robot"), 1.0);
}

TEST_F(StateEstimatorNodeTest, OutOfOrderPoseProducesNothingAndOutliersAreLoggedAtDebug) {
  LogCapturingContext ctx(node_);
  ctx.set_param("warmup_count", int64_t{0});  // a ready track keeps its prediction over an outlier
  ASSERT_TRUE(node_.open(ctx).ok());
  ASSERT_NE(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(1.0)), 1.0), nullptr);
  EXPECT_EQ(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(0.9)), 0.9), nullptr);
  EXPECT_EQ(fire(ctx, pose_msg(Vector3d(0, 0, 0), ns(1.0)), 1.0), nullptr);
  const msg::PushState* outlier = fire(ctx, pose_msg(Vector3d(3.0, 0, 0), ns(1.1)), 1.1);
  ASSERT_NE(outlier, nullptr);
  EXPECT_NEAR(outlier->object().x(), 0.0, 1e-9) << "the prediction, not the outlier";
  EXPECT_NE(ctx.logged_text().find("debug object_pose at 1100000000 ns rejected as outlier"), std::string::npos)
      << ctx.logged_text();
}

TEST_F(StateEstimatorNodeTest, MissingOrStaleRobotStateMeansNotReady) {
  LogCapturingContext ctx(node_);
  ctx.set_param("warmup_count", int64_t{0});
  ASSERT_TRUE(node_.open(ctx).ok());
  const msg::PushState* fresh = fire(ctx, pose_msg(Vector3d(0, 0, 0), 0), 0.0);
  ASSERT_NE(fresh, nullptr);
  EXPECT_TRUE(fresh->ready());

  // Robot sample 0.2 s older than the measurement (default max_robot_age_s = 0.05).
  ctx.set_stamp_ns(ns(0.3));
  ctx.set_input("object_pose", pose_msg(Vector3d(0, 0, 0), ns(0.3)), ns(0.3));
  ctx.set_input("robot_state", robot_msg(0.1, ns(0.1)), ns(0.1));
  ASSERT_TRUE(ctx.fire(node_).ok());
  const auto* stale = ctx.states().back().second;
  EXPECT_FALSE(stale->ready());
  EXPECT_NEAR(stale->robot().x(), 0.05, 1e-12) << "a stale robot state is passed on unchanged";

  ctx.set_stamp_ns(ns(0.4));
  ctx.set_input("object_pose", pose_msg(Vector3d(0, 0, 0), ns(0.4)), ns(0.4));
  ctx.clear_input("robot_state");
  ASSERT_TRUE(ctx.fire(node_).ok());
  EXPECT_FALSE(ctx.states().back().second->ready());
}

TEST_F(StateEstimatorNodeTest, ALargerRobotAgeLimitAcceptsAnOlderSample) {
  LogCapturingContext ctx(node_);
  ctx.set_param("warmup_count", int64_t{0});
  ctx.set_param("max_robot_age_s", 0.3);
  ASSERT_TRUE(node_.open(ctx).ok());
  ctx.set_stamp_ns(ns(0.3));
  ctx.set_input("object_pose", pose_msg(Vector3d(0, 0, 0), ns(0.3)), ns(0.3));
  ctx.set_input("robot_state", robot_msg(0.1, ns(0.1)), ns(0.1));
  ASSERT_TRUE(ctx.fire(node_).ok());
  const msg::PushState* state = ctx.states().back().second;
  EXPECT_TRUE(state->ready());
  EXPECT_NEAR(state->robot().x(), 0.15, 1e-9) << "extrapolated over the 0.2 s gap at 0.5 m/s";
}

// Fires the node on one measurement stamped pose_s whose robot sample (what LATEST_BEFORE hands over) is stamped
// robot_s: the robot's clock, or its stream, behind the poses by pose_s - robot_s. Returns what process() returned.
Status fire_paired(StateEstimatorNode& node, LogCapturingContext& ctx, double pose_s, double robot_s) {
  ctx.set_stamp_ns(ns(pose_s));
  ctx.set_input("object_pose", pose_msg(Vector3d(0.1 * pose_s, 0, 0), ns(pose_s)), ns(pose_s));
  ctx.set_input("robot_state", robot_msg(robot_s, ns(robot_s)), ns(robot_s));
  return ctx.fire(node);
}

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(StateEstimatorNodeTest, AConstantClockOffsetWarnsThenStopsTheRunNamingIt) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  // Motion capture stamped 0.15 s late: each pose at t + 0.15 is paired with the newest robot sample, at t.
  std::optional<double> warned_at, stopped_at;
  Status stop = Status::Ok();
  for (int k = 0; k < 120 * 3; ++k) {
    const double t = k / 120.0;
    const Status s = fire_paired(node_, ctx, t + 0.15, t);
    if (!warned_at && ctx.logged_text().find("warning object poses are stamped") != std::string::npos) warned_at = t;
    if (!s.ok() && !stopped_at) {
      stopped_at = t;
      stop = s;
    }
    if (!stopped_at) {
      EXPECT_FALSE(ctx.stop_reason().has_value()) << "asked to stop at " << t << " s with an ok status";
    }
  }
  ASSERT_TRUE(warned_at.has_value()) << ctx.logged_text();
  EXPECT_NEAR(*warned_at, 1.0, 0.01);
  ASSERT_TRUE(stopped_at.has_value()) << ctx.logged_text();
  EXPECT_NEAR(*stopped_at, 2.0, 0.01);
  ASSERT_TRUE(ctx.stop_reason().has_value());
  const std::string& reason = *ctx.stop_reason();
  EXPECT_NE(reason.find("object poses are stamped 0.150 s after the newest robot state"), std::string::npos) << reason;
  EXPECT_NE(reason.find("max_robot_age_s 0.05 s"), std::string::npos) << reason;
  EXPECT_NE(reason.find("clocks disagree"), std::string::npos) << reason;
  EXPECT_EQ(stop.message(), reason);
  // One warning and one error, however long the graph drains after the stop.
  EXPECT_EQ(count_of(ctx.logged_text(), "warning object poses are stamped 0.150 s"), 1u) << ctx.logged_text();
  EXPECT_EQ(count_of(ctx.logged_text(), "error object poses are stamped 0.150 s"), 1u) << ctx.logged_text();
  EXPECT_TRUE(ctx.states().back().second->object().x() > 0.0);
  EXPECT_FALSE(ctx.states().back().second->ready());
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("robot_state_lag_s"), 0.15, 1e-6);
}

TEST_F(StateEstimatorNodeTest, AnOffsetUnderTheRobotAgeLimitIsAbsorbedAndNeverStops) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  for (int k = 0; k < 120 * 5; ++k) {
    const double t = k / 120.0;
    ASSERT_TRUE(fire_paired(node_, ctx, t + 0.03, t).ok()) << "at " << t << " s";
  }
  EXPECT_FALSE(ctx.stop_reason().has_value());
  EXPECT_EQ(ctx.logged_text().find("object poses are stamped"), std::string::npos) << ctx.logged_text();
  EXPECT_TRUE(ctx.states().back().second->ready()) << "a 0.03 s old robot state is extrapolated and used";
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("robot_state_lag_s"), 0.03, 1e-6);
}

TEST_F(StateEstimatorNodeTest, ALateRobotSampleOrAShortGapNeverStopsTheRun) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  double last_robot = 0;
  for (int k = 0; k < 120 * 8; ++k) {
    const double t = k / 120.0;
    // One late sample at 1 s (0.2 s old), and twice the robot stream pausing for 1.5 s (at 3 s and at 5 s): 3 s
    // of stale robot states in all, never 2 s in a row.
    const bool late = k == 120, paused = (t >= 3.0 && t < 4.5) || (t >= 4.6 && t < 6.1);
    if (!paused) last_robot = t;
    const Status s = fire_paired(node_, ctx, t, late ? t - 0.2 : last_robot);
    ASSERT_TRUE(s.ok()) << "at " << t << " s: " << s.message();
  }
  EXPECT_FALSE(ctx.stop_reason().has_value()) << *ctx.stop_reason();
  EXPECT_TRUE(ctx.states().back().second->ready());
  ASSERT_TRUE(node_.close(ctx).ok());
  EXPECT_GT(ctx.metrics().at("states_without_robot"), 300.0) << "the pauses made states not ready";
  EXPECT_LT(ctx.metrics().at("robot_state_lag_s"), 0.01) << "the median is the usual lag, under one robot period";
}

TEST_F(StateEstimatorNodeTest, ARobotStreamThatStopsStopsTheRunSayingSo) {
  LogCapturingContext ctx(node_);
  ASSERT_TRUE(node_.open(ctx).ok());
  Status last = Status::Ok();
  for (int k = 0; k < 120 * 4 && last.ok(); ++k) last = fire_paired(node_, ctx, k / 120.0, std::min(k, 60) / 120.0);
  ASSERT_FALSE(last.ok());
  ASSERT_TRUE(ctx.stop_reason().has_value());
  EXPECT_NE(ctx.stop_reason()->find("no robot state newer than 0.500 s arrived"), std::string::npos)
      << *ctx.stop_reason();
  EXPECT_EQ(ctx.stop_reason()->find("clocks disagree"), std::string::npos) << *ctx.stop_reason();
}

TEST_F(StateEstimatorNodeTest, ClockOffsetTimeoutZeroOnlyWarns) {
  LogCapturingContext ctx(node_);
  ctx.set_param("clock_offset_timeout_s", 0.0);
  ASSERT_TRUE(node_.open(ctx).ok());
  for (int k = 0; k < 120 * 5; ++k) ASSERT_TRUE(fire_paired(node_, ctx, k / 120.0 + 0.15, k / 120.0).ok());
  EXPECT_FALSE(ctx.stop_reason().has_value());
  EXPECT_EQ(count_of(ctx.logged_text(), "warning object poses are stamped 0.150 s"), 1u) << ctx.logged_text();
}

TEST_F(StateEstimatorNodeTest, AGapLimitBelowTheSkipLimitFailsOpen) {
  LogCapturingContext ctx(node_);
  ctx.set_param("min_dt_s", 0.5);
  ctx.set_param("max_gap_s", 0.2);
  const Status s = node_.open(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("max_gap_s"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::estimator
