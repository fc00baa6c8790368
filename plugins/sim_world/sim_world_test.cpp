// sim_world node: contract, publishing rates and stamps, world time = graph time, commands (good, malformed,
// missing), episode events and stop requests, render randomisation (RGB only, seeded), parameter and asset errors.
// Driven by a test-double context that plays the executor's part for a source (tick at 0, then at each scheduled
// time).

#include "sim_world_node.h"

#include <pushflow/sim/push_world.h>
#include <pushflow/sim/seeded_random.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::sim_world {
namespace {

// Plays the executor for one source node: parameters (defaults unless set), one input, recorded outputs.
class FakeExecutorContextForTest : public ProcessContext {
 public:
  explicit FakeExecutorContextForTest(const NodeContract& contract)
      : contract_(contract),
        logger_(std::make_shared<spdlog::logger>("sim_world_test", std::make_shared<spdlog::sinks::null_sink_mt>())) {
    for (const ParamSpec& p : contract.params) params_.push_back(p.default_value);
  }
  void set_param(const std::string& name, ParamValue v) {
    const ParamSpec* spec = contract_.find_param(name);
    ASSERT_NE(spec, nullptr) << name;
    params_[spec - contract_.params.data()] = std::move(v);
  }
  void set_command(double v, double w, int64_t stamp_ns, bool final = false) {
    msg::Control c;
    c.set_v(v);
    c.set_w(w);
    c.set_final(final);
    command_ = Packet{stamp_ns, stamp_ns, std::make_shared<const msg::Control>(c)};
    has_command_ = true;
  }
  // Ticks the node like the executor does, up to and including t_end_ns, or until it asks to stop.
  void run_until(Node& node, int64_t t_end_ns) {
    while (next_tick_ns_ <= t_end_ns && !stopped_) {
      now_ns_ = next_tick_ns_;
      next_tick_ns_ = std::numeric_limits<int64_t>::max();
      const Status s = node.process(*this);
      ASSERT_TRUE(s.ok()) << s.message();
      ASSERT_GT(next_tick_ns_, now_ns_) << "the source must keep scheduling ticks";
    }
  }
  template <class T>
  std::vector<std::pair<int64_t, const T*>> outputs(const std::string& port) const {
    const PortSpec* spec = contract_.find_output(port);
    EXPECT_NE(spec, nullptr) << port;
    std::vector<std::pair<int64_t, const T*>> found;
    for (const auto& [index, stamp, data] : emitted_)
      if (spec && index == spec - contract_.outputs.data()) found.emplace_back(stamp, static_cast<const T*>(data.get()));
    return found;
  }
  bool stopped() const { return stopped_; }
  const std::string& stop_reason() const { return stop_reason_; }
  int64_t next_tick_ns() const { return next_tick_ns_; }

  const std::string& node_name() const override { return name_; }
  spdlog::logger& log() override { return *logger_; }
  int64_t now_ns() const override { return now_ns_; }
  uint64_t seed() const override { return seed_; }
  void set_seed(uint64_t seed) { seed_ = seed; }
  void request_stop(const std::string& reason) override {
    stopped_ = true;
    stop_reason_ = reason;
  }
  int64_t stamp_ns() const override { return now_ns_; }
  void schedule_tick(int64_t t_ns) override { next_tick_ns_ = t_ns; }

 protected:
  const ParamValue& param_value(int index) const override { return params_[index]; }
  const Packet* input_packet(int index) const override {
    return index == 0 && has_command_ ? &command_ : nullptr;
  }
  void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) override {
    emitted_.push_back({index, stamp_ns, std::move(data)});
  }

 private:
  struct Emitted {
    int index;
    int64_t stamp_ns;
    std::shared_ptr<const void> data;
  };
  NodeContract contract_;
  std::string name_ = "world";
  uint64_t seed_ = 1234;
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<ParamValue> params_;
  Packet command_;
  bool has_command_ = false;
  std::vector<Emitted> emitted_;
  int64_t now_ns_ = 0, next_tick_ns_ = 0;
  bool stopped_ = false;
  std::string stop_reason_;
};

constexpr int64_t kSecond = 1'000'000'000;

TEST(SimWorldNode, ContractIsASourceWithTheSharedPorts) {
  SimWorldNode node;
  const NodeContract& c = node.contract();
  EXPECT_TRUE(c.is_source);
  ASSERT_NE(c.find_input("cmd_vel"), nullptr);
  EXPECT_EQ(c.find_input("cmd_vel")->type.name, "pushflow.msg.Control");
  const std::map<std::string, std::string> outputs = {
      {"image", "pushflow.ImageFrame"},          {"depth", "pushflow.ImageFrame"},
      {"mask", "pushflow.ImageFrame"},           {"robot_pose", "pushflow.msg.Pose"},
      {"robot_state", "pushflow.msg.RobotState"}, {"object_pose_gt", "pushflow.msg.Pose"},
      {"object_state_gt", "pushflow.msg.ObjectState"}, {"camera_info", "pushflow.msg.CameraInfo"},
      {"episode", "pushflow.msg.EpisodeEvent"}};
  for (const auto& [name, type] : outputs) {
    ASSERT_NE(c.find_output(name), nullptr) << name;
    EXPECT_EQ(c.find_output(name)->type.name, type) << name;
  }
  EXPECT_EQ(c.outputs.size(), outputs.size());
  for (const ParamSpec& p : c.params) EXPECT_FALSE(p.doc.empty()) << p.name;
}

TEST(SimWorldNode, PublishesAtItsRatesStampedWithGraphTime) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("render_depth", true);
  ctx.set_param("render_mask", true);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.run_until(node, kSecond / 2);
  const auto poses = ctx.outputs<msg::Pose>("robot_pose");
  ASSERT_EQ(poses.size(), 61u);  // 0 .. 0.5 s at 120 Hz
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(poses[k].first, std::llround(k * 1e9 / 120)) << k;
    EXPECT_EQ(poses[k].second->header().stamp_ns(), poses[k].first);
  }
  const auto images = ctx.outputs<ImageFrame>("image");
  ASSERT_EQ(images.size(), 8u);  // 0 .. 0.5 s at 15 Hz
  EXPECT_EQ(images[1].first, 66'666'667);
  const ImageFrame& frame = *images[0].second;
  EXPECT_EQ(frame.pixels.type(), CV_8UC3);
  EXPECT_EQ(frame.pixels.cols, 640);
  EXPECT_NEAR(frame.camera.fx(), 260.8335, 1e-3);
  EXPECT_DOUBLE_EQ(frame.camera.cx(), 320.0);
  EXPECT_EQ(frame.camera.t_r_c().child_frame_id(), "C");
  EXPECT_EQ(ctx.outputs<ImageFrame>("depth")[0].second->pixels.type(), CV_32FC1);
  EXPECT_GT(cv::countNonZero(ctx.outputs<ImageFrame>("mask")[0].second->pixels), 1000);
  EXPECT_EQ(ctx.outputs<msg::CameraInfo>("camera_info").size(), 1u);
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].second->kind(), msg::EpisodeEvent::START);
  EXPECT_EQ(ctx.outputs<msg::ObjectState>("object_state_gt").size(), 61u);
  ASSERT_TRUE(node.close(ctx).ok());
}

// The node's world, fed the same commands, is the library's world at graph time: same seed mixing, same clock.
TEST(SimWorldNode, WorldTimeEqualsGraphTime) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("trial", int64_t{3});
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_command(0.5, 0.2, 0);
  ctx.run_until(node, kSecond);

  std::unique_ptr<sim::PushWorld> reference;
  ASSERT_TRUE(sim::PushWorld::create(sim::PushWorldConfig(), &reference).ok());
  reference->reset(sim::mix_seed(1234, 3));
  reference->set_command(0.5, 0.2);  // taken at the first tick, t = 0
  reference->advance_to(kSecond);
  const auto states = ctx.outputs<msg::ObjectState>("object_state_gt");
  ASSERT_EQ(states.back().first, kSecond);
  EXPECT_EQ(states.back().second->x(), reference->object_state().x);
  EXPECT_EQ(states.back().second->theta(), reference->object_state().theta);
  EXPECT_EQ(ctx.outputs<msg::RobotState>("robot_state").back().second->y(), reference->robot_state().y);
}

TEST(SimWorldNode, MalformedCommandsNeverReachThePhysics) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_command(std::nan(""), 0.0, 0);
  ctx.run_until(node, kSecond / 10);
  ctx.set_command(0.3, INFINITY, kSecond / 10);
  ctx.run_until(node, kSecond / 2);
  const msg::RobotState* s = ctx.outputs<msg::RobotState>("robot_state").back().second;
  EXPECT_TRUE(std::isfinite(s->x()) && std::isfinite(s->v()));
  EXPECT_NEAR(s->v(), 0.0, 1e-6);  // rejected: the robot still has no command
  // Out of range: clamped to the 1 m/s limit.
  ctx.set_command(7.0, 0.0, kSecond / 2);
  ctx.run_until(node, kSecond / 2 + kSecond * 45 / 100);  // within the command timeout
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 1.0, 0.02);
}

TEST(SimWorldNode, RobotStopsWhenCommandsStopArriving) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("cmd_timeout_s", 0.3);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_command(0.6, 0.0, 0);  // one command, never repeated
  ctx.run_until(node, kSecond / 4);
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 0.6, 0.03);
  ctx.run_until(node, kSecond);
  EXPECT_NEAR(ctx.outputs<msg::RobotState>("robot_state").back().second->v(), 0.0, 1e-3);
}

TEST(SimWorldNode, EpisodeEndIsPublishedAndStopsTheGraph) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("timeout_s", 0.5);
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.run_until(node, 2 * kSecond);
  EXPECT_TRUE(ctx.stopped());
  EXPECT_NE(ctx.stop_reason().find("timeout"), std::string::npos) << ctx.stop_reason();
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].second->kind(), msg::EpisodeEvent::TIMEOUT);
  EXPECT_GE(events[1].first, kSecond / 2);
  EXPECT_LT(events[1].first, kSecond / 2 + kSecond / 100);
}

TEST(SimWorldNode, AFinalCommandEndsThePushAndItIsJudgedWhereTheBoxLies) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("goal", std::vector<double>{1.5, 0.0});
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.set_command(0.5, 0.0, 0);
  for (int i = 1; i < 20; ++i) {  // 2 s at 0.5 m/s, commands at 10 Hz
    ctx.run_until(node, i * kSecond / 10);
    ctx.set_command(0.5, 0.0, i * kSecond / 10);
  }
  ctx.set_command(0.0, 0.0, 2 * kSecond, /*final=*/true);
  ctx.run_until(node, 3 * kSecond);
  EXPECT_TRUE(ctx.stopped());
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].second->kind(), msg::EpisodeEvent::SUCCESS) << events[1].second->detail();
  EXPECT_NE(events[1].second->detail().find("the controller ended the push"), std::string::npos);
  EXPECT_LT(events[1].first, 2 * kSecond + kSecond / 2);  // once the base has ramped down, not at the timeout
}

TEST(SimWorldNode, SeveralEpisodesRunBackToBack) {
  SimWorldNode node;
  FakeExecutorContextForTest ctx(node.contract());
  ctx.set_param("camera_hz", 0.0);
  ctx.set_param("timeout_s", 0.2);
  ctx.set_param("episodes", int64_t{3});
  ASSERT_TRUE(node.open(ctx).ok());
  ctx.run_until(node, 2 * kSecond);
  const auto events = ctx.outputs<msg::EpisodeEvent>("episode");
  ASSERT_EQ(events.size(), 6u);
  for (size_t i = 0; i < events.size(); ++i)
    EXPECT_EQ(events[i].second->kind(), i % 2 == 0 ? msg::EpisodeEvent::START : msg::EpisodeEvent::TIMEOUT) << i;
  EXPECT_NE(events[0].second->detail(), events[2].second->detail());  // different trials
  EXPECT_TRUE(ctx.stopped());
}

// The randomisation the dataset graph uses (graphs/make_dataset.pbtxt).
void set_render_randomisation(FakeExecutorContextForTest& ctx) {
  ctx.set_param("floor_tint_brightness", std::vector<double>{0.5, 1.0});
  ctx.set_param("floor_tint_saturation", std::vector<double>{0.0, 0.5});
  ctx.set_param("floor_texrepeat_scale", std::vector<double>{0.5, 2.0});
  ctx.set_param("light_cone_deg", 40.0);
  ctx.set_param("light_diffuse", std::vector<double>{0.3, 0.9});
  ctx.set_param("ambient_light", std::vector<double>{0.15, 0.5});
  ctx.set_param("exposure_gain", std::vector<double>{0.7, 1.3});
  ctx.set_param("image_noise_sigma", std::vector<double>{0.0, 6.0});
  ctx.set_param("image_blur_sigma_px", std::vector<double>{0.0, 1.2});
}

// Images of a world run for 0.4 s (7 frames at 15 Hz) with the robot standing still.
struct Frames {
  std::vector<cv::Mat> rgb, mask, depth;
};
Frames run_frames(FakeExecutorContextForTest& ctx, SimWorldNode& node) {
  Frames f;
  ctx.set_param("render_mask", true);
  ctx.set_param("render_depth", true);
  const Status s = node.open(ctx);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return f;
  ctx.run_until(node, 4 * kSecond / 10);
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("image")) f.rgb.push_back(frame->pixels);
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("mask")) f.mask.push_back(frame->pixels);
  for (const auto& [stamp, frame] : ctx.outputs<ImageFrame>("depth")) f.depth.push_back(frame->pixels);
  return f;
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) / a.total(); }

TEST(SimWorldNode, RenderRandomisationChangesEachImageButNotTheGroundTruth) {
  SimWorldNode plain_node, varied_node;
  FakeExecutorContextForTest plain_ctx(plain_node.contract()), varied_ctx(varied_node.contract());
  set_render_randomisation(varied_ctx);
  const Frames plain = run_frames(plain_ctx, plain_node), varied = run_frames(varied_ctx, varied_node);
  ASSERT_EQ(plain.rgb.size(), 7u);
  ASSERT_EQ(varied.rgb.size(), plain.rgb.size());
  ASSERT_EQ(varied.mask.size(), plain.mask.size());
  for (size_t k = 0; k < plain.rgb.size(); ++k) {
    EXPECT_GT(mean_abs_difference(plain.rgb[k], varied.rgb[k]), 3.0) << "frame " << k;
    // Same physics, same ground truth: randomisation touches the RGB only.
    EXPECT_EQ(cv::norm(plain.mask[k], varied.mask[k], cv::NORM_INF), 0.0) << "frame " << k;
    EXPECT_EQ(cv::norm(plain.depth[k], varied.depth[k], cv::NORM_INF), 0.0) << "frame " << k;
  }
  // The robot stands still: late frames show the same state, and the same mask, but a new look every time.
  const size_t a = plain.rgb.size() - 2, b = plain.rgb.size() - 1;
  EXPECT_EQ(cv::norm(plain.mask[a], plain.mask[b], cv::NORM_INF), 0.0);
  EXPECT_LT(mean_abs_difference(plain.rgb[a], plain.rgb[b]), 0.5);
  EXPECT_GT(mean_abs_difference(varied.rgb[a], varied.rgb[b]), 3.0);
}

TEST(SimWorldNode, RenderRandomisationIsSeededByTheGraph) {
  SimWorldNode first_node, second_node, other_seed_node;
  FakeExecutorContextForTest first(first_node.contract()), second(second_node.contract()),
      other_seed(other_seed_node.contract());
  set_render_randomisation(first);
  set_render_randomisation(second);
  set_render_randomisation(other_seed);
  other_seed.set_seed(99);
  const Frames a = run_frames(first, first_node), b = run_frames(second, second_node),
               c = run_frames(other_seed, other_seed_node);
  ASSERT_EQ(a.rgb.size(), 7u);
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  ASSERT_EQ(c.rgb.size(), a.rgb.size());
  for (size_t k = 0; k < a.rgb.size(); ++k) EXPECT_EQ(cv::norm(a.rgb[k], b.rgb[k], cv::NORM_INF), 0.0) << k;
  // Another graph seed draws another trial too, so only the looks are compared: the floor far ahead (top rows).
  const cv::Rect far_floor(0, 0, a.rgb[0].cols, a.rgb[0].rows / 4);
  EXPECT_GT(mean_abs_difference(a.rgb[3](far_floor), c.rgb[3](far_floor)), 3.0);
}

TEST(SimWorldNode, NeutralRandomisationSettingsGiveTheDefaultImages) {
  SimWorldNode default_node, neutral_node;
  FakeExecutorContextForTest default_ctx(default_node.contract()), neutral_ctx(neutral_node.contract());
  neutral_ctx.set_param("floor_tint_brightness", std::vector<double>{1.0, 1.0});
  neutral_ctx.set_param("floor_tint_saturation", std::vector<double>{0.0, 0.0});
  neutral_ctx.set_param("floor_texrepeat_scale", std::vector<double>{1.0, 1.0});
  neutral_ctx.set_param("light_cone_deg", 0.0);
  neutral_ctx.set_param("image_noise_sigma", std::vector<double>{0.0, 0.0});
  neutral_ctx.set_param("image_blur_sigma_px", std::vector<double>{0.0, 0.0});
  const Frames a = run_frames(default_ctx, default_node), b = run_frames(neutral_ctx, neutral_node);
  ASSERT_EQ(a.rgb.size(), 7u);
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  for (size_t k = 0; k < a.rgb.size(); ++k) EXPECT_EQ(cv::norm(a.rgb[k], b.rgb[k], cv::NORM_INF), 0.0) << k;
}

TEST(SimWorldNode, BadRandomisationRangesFailOpenNamingTheParameter) {
  const std::vector<std::pair<std::string, ParamValue>> bad = {
      {"floor_tint_brightness", std::vector<double>{0.9, 0.2}},  // min > max
      {"floor_tint_saturation", std::vector<double>{-0.2, 0.5}},  // negative
      {"floor_texrepeat_scale", std::vector<double>{0.0, 2.0}},
      {"light_cone_deg", 120.0},
      {"light_diffuse", std::vector<double>{-0.1, 0.5}},
      {"ambient_light", std::vector<double>{0.5}},  // not a range
      {"image_blur_sigma_px", std::vector<double>{2.0, 1.0}},
      {"image_noise_sigma", std::vector<double>{-1.0}},
      {"image_noise_sigma", std::vector<double>{1.0, 2.0, 3.0}},
      {"exposure_gain", std::vector<double>{1.3, 0.7}},
  };
  for (const auto& [name, value] : bad) {
    SimWorldNode node;
    FakeExecutorContextForTest ctx(node.contract());
    ctx.set_param(name, value);
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_NE(s.message().find(name), std::string::npos) << s.message();
    RecordProperty(name, s.message());
  }
}

TEST(SimWorldNode, BadParametersAndAssetsFailOpenWithAClearMessage) {
  {
    SimWorldNode node;
    FakeExecutorContextForTest ctx(node.contract());
    ctx.set_param("goal", std::vector<double>{1.0});
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("goal"), std::string::npos) << s.message();
  }
  {
    SimWorldNode node;
    FakeExecutorContextForTest ctx(node.contract());
    ctx.set_param("ground_friction", std::vector<double>{0.6, 0.2});
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("ground_friction"), std::string::npos) << s.message();
  }
  {
    SimWorldNode node;
    FakeExecutorContextForTest ctx(node.contract());
    ctx.set_param("assets_dir", std::string("/nonexistent/assets"));
    const Status s = node.open(ctx);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("/nonexistent/assets/box_texture.png"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace pushflow::sim_world
