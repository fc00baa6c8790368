#include "fault_injector_node.h"

#include <pushflow/pose_conversions.h>
#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pushflow::fault_injector {
namespace {

using testing::FakeProcessContext;

constexpr int64_t kMs = 1'000'000;

msg::Scalar scalar(double v) {
  msg::Scalar s;
  s.set_value(v);
  return s;
}

msg::Pose unit_pose(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 2.0, 0.18);
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose_to_msg(T, 0, "W", "O");
}

ImageFrame grey_image() {
  ImageFrame f;
  f.pixels = cv::Mat(60, 80, CV_8UC3, cv::Scalar(100, 100, 100));
  f.camera.set_width(80);
  f.camera.set_height(60);
  return f;
}

// Fires the node with one packet on `port` at `t_ns` (the firing time and the graph clock).
template <class T>
Status feed(FaultInjectorNode& node, FakeProcessContext& ctx, const std::string& port, T value, int64_t t_ns) {
  ctx.clear_inputs();
  ctx.set_stamp_ns(t_ns);
  ctx.set_input(port, std::move(value), t_ns);
  return node.process(ctx);
}

// Feeds scalars 0, 1, 2... every 10 ms; returns the emitted (stamp, value) pairs.
std::vector<std::pair<int64_t, double>> run_scalars(FaultInjectorNode& node, FakeProcessContext& ctx, int n) {
  EXPECT_TRUE(node.open(ctx).ok());
  for (int i = 0; i < n; ++i) EXPECT_TRUE(feed(node, ctx, "scalar", scalar(i), i * 10 * kMs).ok());
  std::vector<std::pair<int64_t, double>> out;
  for (const auto& [stamp, s] : ctx.outputs<msg::Scalar>("scalar_out")) out.emplace_back(stamp, s->value());
  return out;
}

TEST(FaultInjector, EveryInputIsTypedExactOptionalWithAnOutputOfTheSameType) {
  FaultInjectorNode node;
  const NodeContract& c = node.contract();
  EXPECT_EQ(c.inputs.size(), 11u);
  for (const PortSpec& in : c.inputs) {
    SCOPED_TRACE(in.name);
    EXPECT_EQ(in.wiring.policy, InputPolicy::kExact);
    EXPECT_FALSE(in.required);
    const PortSpec* out = c.find_output(in.name + "_out");
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->type.name, in.type.name);
  }
  EXPECT_EQ(c.find_input("image")->type.name, "pushflow.ImageFrame");
  EXPECT_EQ(c.find_input("pose")->type.name, "pushflow.msg.Pose");
}

TEST(FaultInjector, WithoutFaultsEveryPacketPassesUnchangedAndIsCounted) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  const auto out = run_scalars(node, ctx, 20);
  ASSERT_EQ(out.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(out[i], std::make_pair(i * 10 * kMs, static_cast<double>(i)));
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("received"), 20);
  EXPECT_EQ(ctx.metrics().at("emitted"), 20);
  EXPECT_EQ(ctx.metrics().at("dropped_random"), 0);
}

TEST(FaultInjector, RandomDropsFollowTheProbabilityAndTheSeed) {
  FaultInjectorNode a, b, c;
  FakeProcessContext ctx_a(a), ctx_b(b), ctx_c(c);
  for (FakeProcessContext* ctx : {&ctx_a, &ctx_b, &ctx_c}) ctx->set_param("drop_probability", 0.3);
  ctx_c.set_seed(8);
  const auto out_a = run_scalars(a, ctx_a, 2000), out_b = run_scalars(b, ctx_b, 2000),
             out_c = run_scalars(c, ctx_c, 2000);
  EXPECT_EQ(out_a, out_b);  // same seed, same drops
  EXPECT_NE(out_a, out_c);
  EXPECT_NEAR(out_a.size() / 2000.0, 0.7, 0.04);
  ASSERT_TRUE(a.close(ctx_a).ok());
  EXPECT_EQ(ctx_a.metrics().at("dropped_random"), 2000 - static_cast<double>(out_a.size()));
}

TEST(FaultInjector, ABurstDropsEveryPacketForBurstS) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("burst_rate_hz", 0.5);
  ctx.set_param("burst_s", 0.2);
  const auto out = run_scalars(node, ctx, 3000);  // 30 s at 100 Hz: about 15 bursts of 20 packets
  std::vector<int64_t> gaps;
  for (size_t i = 1; i < out.size(); ++i)
    if (out[i].first - out[i - 1].first > 10 * kMs) gaps.push_back((out[i].first - out[i - 1].first) / kMs - 10);
  ASSERT_GE(gaps.size(), 5u);
  for (int64_t g : gaps) EXPECT_GE(g, 200);  // each gap is at least one whole burst (bursts may run back to back)
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("dropped_burst"), 3000 - static_cast<double>(out.size()));
  EXPECT_EQ(ctx.metrics().at("dropped_random"), 0);
}

TEST(FaultInjector, AHeldDelayKeepsTheStampAndEmitsAtTheFirstFiringAfterTheDueTime) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("delay_s", 0.025);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(feed(node, ctx, "scalar", scalar(0), 0).ok());
  ASSERT_TRUE(feed(node, ctx, "scalar", scalar(1), 10 * kMs).ok());
  ASSERT_TRUE(feed(node, ctx, "scalar", scalar(2), 20 * kMs).ok());
  EXPECT_TRUE(ctx.outputs<msg::Scalar>("scalar_out").empty());  // nothing due before 25 ms
  ASSERT_TRUE(feed(node, ctx, "scalar", scalar(3), 30 * kMs).ok());
  auto out = ctx.outputs<msg::Scalar>("scalar_out");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first, 0);  // the packet of 0 ms, released at 30 ms with its own stamp
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("delayed"), 4);
  EXPECT_EQ(ctx.metrics().at("held_at_close"), 3);
}

TEST(FaultInjector, JitterReordersAndEveryOutOfOrderPacketIsCounted) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("jitter_s", 0.05);
  const auto out = run_scalars(node, ctx, 500);
  int64_t out_of_order = 0, last = INT64_MIN;
  for (const auto& [stamp, v] : out) {
    if (stamp < last) ++out_of_order;
    else last = stamp;
  }
  EXPECT_GT(out_of_order, 10);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("emitted_out_of_order"), out_of_order);
  EXPECT_EQ(ctx.metrics().at("emitted") + ctx.metrics().at("held_at_close"), 500);
}

TEST(FaultInjector, AStampDelayEmitsAtOnceStampedLater) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("delay_s", 0.04);
  ctx.set_param("delay_mode", std::string("stamp"));
  const auto out = run_scalars(node, ctx, 5);
  ASSERT_EQ(out.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(out[i].first, (i * 10 + 40) * kMs);
}

TEST(FaultInjector, DuplicatesShareTheStamp) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("duplicate_probability", 1.0);
  const auto out = run_scalars(node, ctx, 3);
  ASSERT_EQ(out.size(), 6u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(out[2 * i], out[2 * i + 1]);
    EXPECT_EQ(out[2 * i].second, i);
  }
}

TEST(FaultInjector, AReorderedPacketFollowsTheNextOneAndIsCountedOutOfOrder) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("reorder_probability", 0.3);
  const auto out = run_scalars(node, ctx, 400);
  ASSERT_TRUE(node.close(ctx).ok());
  const double reordered = ctx.metrics().at("reordered");
  EXPECT_NEAR(reordered / 400, 0.3, 0.07);
  // A packet right after a reordered one is emitted before it; runs of reordered packets shift by one each.
  int64_t behind = 0;
  for (size_t i = 1; i < out.size(); ++i) behind += out[i].first < out[i - 1].first;
  EXPECT_GT(behind, 0);
  EXPECT_EQ(ctx.metrics().at("emitted_out_of_order"), behind);
  EXPECT_EQ(out.size() + ctx.metrics().at("held_at_close"), 400u);
}

TEST(FaultInjector, BackwardsStampsGoBackByBackwardsS) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("backwards_probability", 1.0);
  ctx.set_param("backwards_s", 0.015);
  const auto out = run_scalars(node, ctx, 4);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].first, 0);  // never before 0
  EXPECT_EQ(out[1].first, 0);
  EXPECT_EQ(out[2].first, 5 * kMs);
  EXPECT_EQ(out[3].first, 15 * kMs);
}

TEST(FaultInjector, BlackFramesAreZeroAndTheInputIsUntouched) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("black_frame_probability", 1.0);
  ASSERT_TRUE(node.open(ctx).ok());
  const ImageFrame in = grey_image();
  ASSERT_TRUE(feed(node, ctx, "image", in, 0).ok());
  const ImageFrame* out = ctx.last_output<ImageFrame>("image_out");
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->pixels.size(), in.pixels.size());
  EXPECT_EQ(cv::countNonZero(out->pixels.reshape(1)), 0);
  EXPECT_EQ(out->camera.width(), 80u);
  EXPECT_EQ(cv::countNonZero(in.pixels.reshape(1) != 100), 0);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("black_frames"), 1);
}

TEST(FaultInjector, NoiseBlocksChangeSquaresOfTheSeedsChoosing) {
  std::vector<cv::Mat> outs;
  for (uint64_t seed : {3, 3, 4}) {
    FaultInjectorNode node;
    FakeProcessContext ctx(node);
    ctx.set_seed(seed);
    ctx.set_param("noise_block_probability", 1.0);
    ctx.set_param("noise_blocks", int64_t{2});
    ctx.set_param("noise_block_size_ratio", 0.25);
    ASSERT_TRUE(node.open(ctx).ok());
    const ImageFrame in = grey_image();
    ASSERT_TRUE(feed(node, ctx, "image", in, 0).ok());
    outs.push_back(ctx.last_output<ImageFrame>("image_out")->pixels);
    EXPECT_EQ(cv::countNonZero(in.pixels.reshape(1) != 100), 0);
    const int changed = cv::countNonZero(outs.back().reshape(1) != 100);
    EXPECT_GT(changed, 0);
    EXPECT_LE(changed, 2 * 15 * 15 * 3);  // two 15 x 15 squares at most (0.25 of 60 rows)
  }
  EXPECT_EQ(cv::countNonZero(outs[0].reshape(1) != outs[1].reshape(1)), 0);
  EXPECT_GT(cv::countNonZero(outs[0].reshape(1) != outs[2].reshape(1)), 0);
}

TEST(FaultInjector, NanPosesHaveOneNanAndAreRejectedByCheckPose) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("nan_probability", 1.0);
  ASSERT_TRUE(node.open(ctx).ok());
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(feed(node, ctx, "pose", unit_pose(i), i * kMs).ok());
    const msg::Pose& p = *ctx.last_output<msg::Pose>("pose_out");
    const double v[] = {p.position().x(), p.position().y(), p.position().z(), p.orientation().w(),
                        p.orientation().x(), p.orientation().y(), p.orientation().z()};
    int nans = 0;
    for (double x : v) nans += std::isnan(x);
    EXPECT_EQ(nans, 1);
    EXPECT_FALSE(check_pose(p, "pose").ok());
  }
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("nan_poses"), 20);
}

TEST(FaultInjector, NonUnitQuaternionsAreNoRotationButKeepTheirDirection) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("non_unit_quaternion_probability", 1.0);
  ASSERT_TRUE(node.open(ctx).ok());
  const msg::Pose in = unit_pose(1.0);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(feed(node, ctx, "pose", in, i * kMs).ok());
    const msg::Quaternion& q = ctx.last_output<msg::Pose>("pose_out")->orientation();
    const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    EXPECT_TRUE((norm >= 0.49 && norm <= 0.84) || (norm >= 1.19 && norm <= 2.01)) << norm;
    EXPECT_FALSE(is_rotation(q));
    EXPECT_NEAR(q.z() / q.w(), in.orientation().z() / in.orientation().w(), 1e-12);
  }
}

TEST(FaultInjector, ContentFaultsLeaveOtherTypesAlone) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("nan_probability", 1.0);
  ctx.set_param("black_frame_probability", 1.0);
  const auto out = run_scalars(node, ctx, 5);
  EXPECT_EQ(out.size(), 5u);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("nan_poses"), 0);
  EXPECT_EQ(ctx.metrics().at("black_frames"), 0);
}

TEST(FaultInjector, APresetReplacesTheIndividualParameters) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("duplicate_probability", 1.0);
  ctx.set_param("fault", std::string("drop"));
  ASSERT_TRUE(node.open(ctx).ok());
  EXPECT_EQ(node.settings().drop_probability, 0.3);
  EXPECT_EQ(node.settings().duplicate_probability, 0.0);
  EXPECT_NE(ctx.log_text().find("preset 'drop'"), std::string::npos);
  for (const std::string& preset : preset_names()) {
    FaultSettings s;
    ASSERT_TRUE(preset_settings(preset, &s));
    EXPECT_TRUE(s.validate().ok()) << preset;
  }
}

TEST(FaultInjector, BadSettingsNameTheParameter) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("burst_rate_hz", 1.0);
  const Status s = node.open(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("burst_s"), std::string::npos) << s.message();
}

TEST(FaultInjector, PacketsOnTwoInputsAtOnceAreAnError) {
  FaultInjectorNode node;
  FakeProcessContext ctx(node);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_input("scalar", scalar(1), 0);
  ctx.set_input("pose", unit_pose(0), 0);
  const Status s = node.process(ctx);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("connect only one"), std::string::npos) << s.message();
  EXPECT_TRUE(ctx.outputs<msg::Scalar>("scalar_out").empty());
}

}  // namespace
}  // namespace pushflow::fault_injector
