// sim_world node: contract, publishing rates and stamps, world time = graph time, commands (good, malformed,
// missing), episode events and stop requests, parameter and asset errors. Driven by a test-double context that
// plays the executor's part for a source (tick at 0, then at each scheduled time).

#include "sim_world_node.h"

#include <pushflow/sim/push_world.h>
#include <pushflow/sim/seeded_random.h>

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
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
  uint64_t seed() const override { return 1234; }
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
