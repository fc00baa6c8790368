// scalar_source node: the counter, its rate and bursts, and the end of the stream after `count` values.

#include "scalar_source_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

namespace pushflow::scalar_source {
namespace {

using testing::FakeProcessContext;

TEST(ScalarSourceNode, EmitsTheCounterAtItsRateAndEndsAfterCount) {
  ScalarSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("count", int64_t{5});
  ctx.set_param("rate_hz", 4.0);
  ASSERT_TRUE(node.contract().is_source);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 10'000'000'000).ok());
  const auto out = ctx.outputs<msg::Scalar>("out");
  ASSERT_EQ(out.size(), 5u);
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].first, static_cast<int64_t>(k) * 250'000'000) << k;
    EXPECT_EQ(out[k].second->header().stamp_ns(), out[k].first) << k;
    EXPECT_EQ(out[k].second->value(), static_cast<double>(k)) << k;
  }
  EXPECT_FALSE(ctx.next_tick_ns().has_value()) << "the stream ends after count values";
}

TEST(ScalarSourceNode, ABurstSharesItsTicksTimestamp) {
  ScalarSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("count", int64_t{7});
  ctx.set_param("burst", int64_t{3});
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 10'000'000'000).ok());
  const auto out = ctx.outputs<msg::Scalar>("out");
  ASSERT_EQ(out.size(), 7u);  // 3 + 3 + 1
  const int64_t period = 100'000'000;  // the default 10 Hz
  const int64_t expected_stamps[] = {0, 0, 0, period, period, period, 2 * period};
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].first, expected_stamps[k]) << k;
    EXPECT_EQ(out[k].second->value(), static_cast<double>(k)) << k;
  }
}

TEST(ScalarSourceNode, CountZeroKeepsTicking) {
  ScalarSourceNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("count", int64_t{0});
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 1'000'000'000).ok());
  EXPECT_EQ(ctx.outputs<msg::Scalar>("out").size(), 11u);  // 0 .. 1 s at 10 Hz
  ASSERT_TRUE(ctx.next_tick_ns().has_value());
  EXPECT_EQ(*ctx.next_tick_ns(), 1'100'000'000);
}

}  // namespace
}  // namespace pushflow::scalar_source
