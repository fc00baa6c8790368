// The SDK as a plugin author sees it: contracts, parameter bindings, and the FakeProcessContext test double driving
// real plugins loaded from their .so files.
#include "test_util.h"

#include <pushflow/image.h>
#include <pushflow/pose_conversions.h>
#include <pushflow/testing/fake_process_context.h>

#include <optional>
#include <stdexcept>

namespace pushflow::testing {
namespace {

runtime::NodePtr load_node(runtime::PluginLoader& loader, const std::string& plugin) {
  const runtime::LoadedPlugin* p = nullptr;
  const Status s = loader.load(plugin, &p);
  EXPECT_TRUE(s.ok()) << s.message();
  return p ? p->create() : runtime::NodePtr(nullptr, nullptr);
}

TEST(Sdk, RelayMultipliesByItsGainAndKeepsTheStamp) {
  runtime::PluginLoader loader(test_search_path());
  auto node = load_node(loader, "scalar_relay");
  ASSERT_TRUE(node);
  FakeProcessContext ctx(*node);  // writes parameters into the node's bound fields
  ctx.set_param("gain", 2.5);
  ASSERT_TRUE(node->open(ctx).ok());
  msg::Scalar in;
  in.set_value(4);
  ctx.set_input("in", in, 1000);
  ctx.set_stamp_ns(1000);
  ASSERT_TRUE(node->process(ctx).ok());
  const auto out = ctx.outputs<msg::Scalar>("out");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first, 1000);
  EXPECT_DOUBLE_EQ(out[0].second->value(), 10.0);
}

TEST(Sdk, FakeContextGivesTheLastOutputOfAPortOrNull) {
  runtime::PluginLoader loader(test_search_path());
  auto node = load_node(loader, "scalar_relay");
  ASSERT_TRUE(node);
  FakeProcessContext ctx(node->contract());
  ASSERT_TRUE(node->open(ctx).ok());
  EXPECT_EQ(ctx.last_output<msg::Scalar>("out"), nullptr);  // nothing emitted yet
  for (double v : {1.0, 2.0}) {
    msg::Scalar in;
    in.set_value(v);
    ctx.set_input("in", in, 0);
    ASSERT_TRUE(node->process(ctx).ok());
  }
  ASSERT_NE(ctx.last_output<msg::Scalar>("out"), nullptr);
  EXPECT_DOUBLE_EQ(ctx.last_output<msg::Scalar>("out")->value(), 2.0);  // the gain defaults to 1
  ctx.clear_outputs();
  EXPECT_EQ(ctx.last_output<msg::Scalar>("out"), nullptr);
}

// A node as a plugin author writes one, with a range bound each way, two 2-vectors and a sampled input whose
// is_new() it keeps per firing.
class PairsAndSamples : public Node {
 public:
  struct Range {
    double min = 1.0, max = 2.0;
  };
  struct Options {
    double friction_min = 0.5, friction_max = 1.5;
    Range window;
    std::optional<Range> spread;  // unset unless the graph sets it
    Eigen::Vector2d goal{5.0, 0.0};
    std::optional<Eigen::Vector2f> offset;
  };
  PairsAndSamples() {
    drive_ = declare_input<msg::Scalar>("drive", "fires the node");
    held_ = declare_input<msg::Scalar>("held", "a sampled stream", InputWiring::latest_before());
    bind_range("friction", &options.friction_min, &options.friction_max, "two fields", {0, 2});
    bind_range("window", &options.window, "a struct with min and max");
    bind_range("spread", &options.spread, "an optional range");
    bind_param("goal", &options.goal, "a 2-vector", {-10, 10});
    bind_param("offset", &options.offset, "an optional 2-vector");
  }
  Status process(ProcessContext& ctx) override {
    held_was_new.push_back(ctx.is_new(held_));
    return Status::Ok();
  }
  Options options;
  std::vector<bool> held_was_new;

 private:
  InputPort<msg::Scalar> drive_, held_;
};

std::vector<double> default_of(const NodeContract& c, const std::string& name) {
  return std::get<std::vector<double>>(c.find_param(name)->default_value);
}

TEST(Sdk, RangesAndTwoVectorsAreTwoNumbersWrittenIntoTheirFields) {
  PairsAndSamples node;
  const NodeContract& c = node.contract();
  for (const char* name : {"friction", "window", "spread"}) EXPECT_EQ(c.find_param(name)->type, ParamType::kRange);
  for (const char* name : {"goal", "offset"}) EXPECT_EQ(c.find_param(name)->type, ParamType::kVector2);
  EXPECT_EQ(default_of(c, "friction"), (std::vector<double>{0.5, 1.5}));
  EXPECT_EQ(default_of(c, "window"), (std::vector<double>{1.0, 2.0}));
  EXPECT_TRUE(default_of(c, "spread").empty());
  EXPECT_EQ(default_of(c, "goal"), (std::vector<double>{5.0, 0.0}));
  EXPECT_TRUE(default_of(c, "offset").empty());

  FakeProcessContext ctx(node);
  ctx.set_param("friction", std::vector<double>{0.2, 0.4});
  ctx.set_param("window", std::vector<double>{3.0, 4.0});
  ctx.set_param("spread", std::vector<double>{0.1, 0.3});
  ctx.set_param("goal", std::vector<double>{1.5, -2.5});
  ctx.set_param("offset", std::vector<double>{0.25, 0.5});
  EXPECT_EQ(node.options.friction_min, 0.2);
  EXPECT_EQ(node.options.friction_max, 0.4);
  EXPECT_EQ(node.options.window.min, 3.0);
  EXPECT_EQ(node.options.window.max, 4.0);
  ASSERT_TRUE(node.options.spread.has_value());
  EXPECT_EQ(node.options.spread->max, 0.3);
  EXPECT_EQ(node.options.goal, Eigen::Vector2d(1.5, -2.5));
  ASSERT_TRUE(node.options.offset.has_value());
  EXPECT_EQ(*node.options.offset, Eigen::Vector2f(0.25f, 0.5f));
  // The fields hold two numbers: another count is refused (the runtime names node and parameter, validator_test).
  EXPECT_THROW(ctx.set_param("goal", std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(ctx.set_param("window", 2.0), std::invalid_argument);
}

TEST(Sdk, AHeldSampleIsNewToTheFirstFiringOnly) {
  PairsAndSamples node;
  FakeProcessContext ctx(node);
  msg::Scalar s;
  ctx.set_input("held", s, 0);
  for (int64_t t : {0, 100}) {  // two firings see the held sample of 0 ns
    ctx.set_input("drive", s, t);
    ASSERT_TRUE(ctx.fire(node).ok());
  }
  ctx.set_input("held", s, 150);  // a new sample, for the next firing
  ctx.set_input("drive", s, 200);
  ASSERT_TRUE(ctx.fire(node).ok());
  EXPECT_EQ(node.held_was_new, (std::vector<bool>{true, false, true}));
}

TEST(Sdk, SourceSchedulesItsNextTickAndEndsItsStream) {
  runtime::PluginLoader loader(test_search_path());
  auto node = load_node(loader, "scalar_source");
  ASSERT_TRUE(node);
  EXPECT_TRUE(node->contract().is_source);
  FakeProcessContext ctx(*node);
  ctx.set_param("count", int64_t{2});
  ctx.set_param("rate_hz", 10.0);
  ASSERT_TRUE(node->open(ctx).ok());
  ASSERT_TRUE(node->process(ctx).ok());
  ASSERT_TRUE(ctx.next_tick_ns().has_value());
  EXPECT_EQ(*ctx.next_tick_ns(), 100'000'000);
  FakeProcessContext last(node->contract());  // from the contract: the node's bound parameters stay as set
  ASSERT_TRUE(node->process(last).ok());
  EXPECT_FALSE(last.next_tick_ns().has_value());  // two values emitted: the stream has ended
}

TEST(Sdk, InterpolationOfPosesSlerpsAndLerps) {
  msg::Pose a, b;
  a.mutable_header()->set_stamp_ns(0);
  b.mutable_header()->set_stamp_ns(100);
  a.mutable_orientation()->set_w(1);
  b.mutable_position()->set_x(2);
  b.mutable_orientation()->set_w(std::cos(M_PI / 4));  // 90 deg about z
  b.mutable_orientation()->set_z(std::sin(M_PI / 4));
  const msg::Pose m = interpolate_pose(a, b, 0.5);
  EXPECT_EQ(m.header().stamp_ns(), 50);
  EXPECT_DOUBLE_EQ(m.position().x(), 1.0);
  EXPECT_NEAR(m.orientation().w(), std::cos(M_PI / 8), 1e-12);
  EXPECT_NEAR(m.orientation().z(), std::sin(M_PI / 8), 1e-12);
}

TEST(Sdk, PoseConversionsRoundTripThroughTheMessage) {
  const Eigen::Isometry3d T_W_O = Eigen::Translation3d(0.4, -1.2, 0.18) *
                                  Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const msg::Pose m = pose_to_msg(T_W_O, 1234, "W", "O");
  EXPECT_EQ(m.header().stamp_ns(), 1234);
  EXPECT_EQ(m.header().frame_id(), "W");
  EXPECT_EQ(m.child_frame_id(), "O");
  EXPECT_DOUBLE_EQ(m.position().y(), -1.2);
  EXPECT_TRUE(pose_from_msg(m).isApprox(T_W_O, 1e-12));
}

TEST(Sdk, PoseConversionsNormalizeTheQuaternionWhenReading) {
  msg::Pose m;
  m.mutable_position()->set_x(1.0);
  m.mutable_orientation()->set_w(2.0 * std::cos(M_PI / 4));  // 90 deg about z, twice unit length
  m.mutable_orientation()->set_z(2.0 * std::sin(M_PI / 4));
  const Eigen::Isometry3d T = pose_from_msg(m);
  EXPECT_TRUE(T.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((T * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 1, 0), 1e-12));
  EXPECT_NEAR(quaternion_from_msg(m.orientation()).norm(), 1.0, 1e-12);
}

TEST(Sdk, InterpolationOfHeadingsTakesTheShortArc) {
  msg::RobotState a, b;
  a.set_theta(M_PI - 0.1);
  b.set_theta(-M_PI + 0.1);
  EXPECT_NEAR(std::abs(interpolate_robot_state(a, b, 0.5).theta()), M_PI, 1e-12);
}

TEST(Sdk, ImageFramesRoundTripThroughTheirCodec) {
  ImageFrame f;
  f.pixels = cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  f.camera.set_fx(260.8);
  std::string bytes;
  ASSERT_TRUE(PortTraits<ImageFrame>::encode(f, &bytes));
  ImageFrame g;
  ASSERT_TRUE(PortTraits<ImageFrame>::decode(bytes, &g));
  EXPECT_EQ(g.pixels.size(), f.pixels.size());
  EXPECT_EQ(cv::norm(g.pixels, f.pixels, cv::NORM_INF), 0.0);
  EXPECT_DOUBLE_EQ(g.camera.fx(), 260.8);
  EXPECT_FALSE(PortTraits<ImageFrame>::decode("not an image", &g));
}

// A header whose size or type does not match its data is refused before any pixels are allocated (inputs kept in
// tests/fuzz/corpus/image_codec/regression_*: 100000 x 100000 RGB in 10 bytes made OpenCV try to allocate 30 GB and
// throw).
TEST(Sdk, ImageCodecRefusesAHeaderThatDoesNotMatchItsData) {
  auto encoded = [](uint32_t width, uint32_t height, int cv_type, size_t data_bytes) {
    msg::Image m;
    m.set_width(width);
    m.set_height(height);
    m.set_cv_type(cv_type);
    m.set_data(std::string(data_bytes, '\x07'));
    return m.SerializeAsString();
  };
  ImageFrame g;
  EXPECT_FALSE(PortTraits<ImageFrame>::decode(encoded(100000, 100000, CV_8UC3, 0), &g));
  EXPECT_FALSE(PortTraits<ImageFrame>::decode(encoded(0x7fffffff, 0x7fffffff, CV_64FC(512), 16), &g));
  EXPECT_FALSE(PortTraits<ImageFrame>::decode(encoded(2, 2, CV_8UC3, 11), &g));
  EXPECT_FALSE(PortTraits<ImageFrame>::decode(encoded(2, 2, 0x10000 + CV_8UC3, 12), &g));  // bits above the type
  EXPECT_FALSE(PortTraits<ImageFrame>::decode(encoded(2, 2, -1, 12), &g));
  ASSERT_TRUE(PortTraits<ImageFrame>::decode(encoded(2, 2, CV_8UC3, 12), &g));
  EXPECT_EQ(g.pixels.type(), CV_8UC3);
  EXPECT_EQ(g.pixels.at<cv::Vec3b>(1, 1)[2], 7);
  ASSERT_TRUE(PortTraits<ImageFrame>::decode(encoded(0, 0, CV_8UC3, 0), &g));
  EXPECT_TRUE(g.pixels.empty());
}

TEST(Sdk, EveryMessageTypeRoundTripsThroughItsPortCodec) {
  msg::Control c;
  c.set_v(0.4);
  c.set_w(-0.2);
  const PortType t = port_type_of<msg::Control>();
  EXPECT_EQ(t.name, "pushflow.msg.Control");
  std::string bytes;
  ASSERT_TRUE(t.encode(&c, &bytes));
  const auto back = std::static_pointer_cast<const msg::Control>(t.decode(bytes));
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->w(), -0.2);
  EXPECT_EQ(t.interpolate, nullptr);  // commands are not interpolated
  EXPECT_NE(port_type_of<msg::Pose>().interpolate, nullptr);
}

}  // namespace
}  // namespace pushflow::testing
