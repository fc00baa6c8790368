// scalar_relay node: each value times the gain, at the input's timestamp.

#include "scalar_relay_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

namespace pushflow::scalar_relay {
namespace {

using testing::FakeProcessContext;

msg::Scalar scalar(double value, int64_t stamp_ns) {
  msg::Scalar s;
  s.mutable_header()->set_stamp_ns(stamp_ns);
  s.set_value(value);
  return s;
}

TEST(ScalarRelayNode, PassesEachValueTimesTheGainAtItsTimestamp) {
  ScalarRelayNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("gain", -2.5);
  ASSERT_TRUE(node.open(ctx).ok());
  for (int k = 0; k < 3; ++k) {
    const int64_t t = 1000 + k * 100;
    ctx.set_stamp_ns(t);
    ctx.set_input("in", scalar(k + 1.0, t), t);
    ASSERT_TRUE(node.process(ctx).ok());
  }
  const auto out = ctx.outputs<msg::Scalar>("out");
  ASSERT_EQ(out.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out[k].first, 1000 + k * 100);
    EXPECT_EQ(out[k].second->header().stamp_ns(), out[k].first);
    EXPECT_DOUBLE_EQ(out[k].second->value(), -2.5 * (k + 1.0));
  }
}

TEST(ScalarRelayNode, TheDefaultGainPassesValuesUnchanged) {
  ScalarRelayNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_input("in", scalar(0.125, 7), 7);
  ctx.set_stamp_ns(7);
  ASSERT_TRUE(node.process(ctx).ok());
  ASSERT_NE(ctx.last_output<msg::Scalar>("out"), nullptr);
  EXPECT_EQ(ctx.last_output<msg::Scalar>("out")->value(), 0.125);
}

}  // namespace
}  // namespace pushflow::scalar_relay
