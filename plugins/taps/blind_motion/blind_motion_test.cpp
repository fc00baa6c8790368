#include "blind_motion_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

namespace pushflow::blind_motion {
namespace {

using testing::FakeProcessContext;

constexpr int64_t kMs = 1'000'000;

msg::RobotState robot(double v, double w = 0.0) {
  msg::RobotState r;
  r.set_v(v);
  r.set_w(w);
  return r;
}

msg::PushState estimate(bool ready) {
  msg::PushState s;
  s.set_ready(ready);
  return s;
}

// One robot sample at t_ms, with the latest estimate (if any) stamped estimate_ms.
void sample(BlindMotionNode& node, FakeProcessContext& ctx, int64_t t_ms, double v, std::optional<bool> ready = {},
            int64_t estimate_ms = -1) {
  ctx.clear_inputs();
  ctx.set_stamp_ns(t_ms * kMs);
  ctx.set_input("robot_state", robot(v), t_ms * kMs);
  if (ready) ctx.set_input("estimate", estimate(*ready), estimate_ms * kMs);
  ASSERT_TRUE(node.process(ctx).ok());
}

TEST(BlindMotion, RobotStateDrivesAndTheEstimateIsSampled) {
  BlindMotionNode node;
  EXPECT_EQ(node.contract().find_input("robot_state")->wiring.policy, InputPolicy::kExact);
  const PortSpec* e = node.contract().find_input("estimate");
  EXPECT_EQ(e->wiring.policy, InputPolicy::kLatestBefore);
  EXPECT_FALSE(e->required);
}

TEST(BlindMotion, MotionAfterTheLastReadyEstimateIsMeasured) {
  BlindMotionNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  sample(node, ctx, 0, 0.0);                // standing, no estimate yet
  sample(node, ctx, 100, 0.3, true, 100);   // moving with a fresh estimate
  sample(node, ctx, 200, 0.3, true, 200);
  sample(node, ctx, 300, 0.3, false, 300);  // not ready: no longer valid
  sample(node, ctx, 700, 0.2, false, 300);  // still moving 0.5 s after the last ready one
  sample(node, ctx, 800, 0.0, false, 300);  // stopped: no longer counts
  sample(node, ctx, 2000, 0.0, true, 2000);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("blind_motion_max_s"), 0.5, 1e-12);
  EXPECT_NEAR(ctx.metrics().at("estimate_gap_max_s"), 1.8, 1e-12);
  EXPECT_EQ(ctx.metrics().at("moving_samples"), 4);
}

TEST(BlindMotion, MovingBeforeAnyEstimateCountsFromTheFirstSample) {
  BlindMotionNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  sample(node, ctx, 100, 0.0);
  sample(node, ctx, 400, 0.0);
  ctx.clear_inputs();
  ctx.set_stamp_ns(600 * kMs);
  ctx.set_input("robot_state", robot(0.0, 0.5), 600 * kMs);  // turning on the spot is motion too
  ASSERT_TRUE(node.process(ctx).ok());
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("blind_motion_max_s"), 0.5, 1e-12);
  EXPECT_NEAR(ctx.metrics().at("estimate_gap_max_s"), 0.5, 1e-12);  // never valid: the whole run
}

TEST(BlindMotion, AHealthyLoopStaysNearItsEstimateRate) {
  BlindMotionNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  for (int64_t t = 0; t <= 3000; t += 10) sample(node, ctx, t, 0.4, true, t / 50 * 50);  // 20 Hz estimates
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_NEAR(ctx.metrics().at("blind_motion_max_s"), 0.04, 1e-12);
  EXPECT_NEAR(ctx.metrics().at("estimate_gap_max_s"), 0.05, 1e-12);
}

}  // namespace
}  // namespace pushflow::blind_motion
