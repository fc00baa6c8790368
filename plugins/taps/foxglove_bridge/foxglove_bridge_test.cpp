#include "foxglove_bridge_node.h"
#include "protocol.h"
#include "ws_server.h"

#include <pushflow/testing/fake_process_context.h>

#include <foxglove/CompressedImage.pb.h>
#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <websocketpp/base64/base64.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <regex>
#include <thread>

namespace pushflow::foxglove_bridge {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

uint64_t read_le(const std::string& bytes, size_t offset, int width) {
  uint64_t value = 0;
  for (int i = 0; i < width; ++i) value |= uint64_t{static_cast<uint8_t>(bytes[offset + i])} << (8 * i);
  return value;
}

// A Foxglove client on websocketpp, with its own thread; what the server sends is queued for the test to wait on.
// stall() blocks its thread in the next message handler, so that it reads nothing more until release().
class TestClient {
 public:
  struct Received {
    bool binary;
    std::string payload;
  };

  explicit TestClient(int port, bool offer_subprotocol = true) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio(&io_);
    client_.set_open_handler([this](websocketpp::connection_hdl) { notify([this] { open_ = true; }); });
    client_.set_fail_handler([this](websocketpp::connection_hdl) { notify([this] { failed_ = true; }); });
    client_.set_close_handler([this](websocketpp::connection_hdl) { notify([this] { failed_ = true; }); });
    client_.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr m) {
      std::unique_lock lock(mutex_);
      received_.push_back({m->get_opcode() == websocketpp::frame::opcode::binary, m->get_payload()});
      changed_.notify_all();
      changed_.wait(lock, [this] { return !stalled_; });
    });
    websocketpp::lib::error_code ec;
    connection_ = client_.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    EXPECT_FALSE(ec) << ec.message();
    if (offer_subprotocol) connection_->add_subprotocol(kSubprotocol);
    client_.connect(connection_);
    thread_ = std::thread([this] { io_.run(); });
  }
  // Closes the connection once it is open (waiting for the handshakes 5 s at most each), then stops.
  ~TestClient() {
    release();
    wait_open();
    asio::post(io_, [this] {
      websocketpp::lib::error_code ec;
      connection_->close(websocketpp::close::status::normal, "", ec);
    });
    wait([this] { return failed_; });
    io_.stop();
    thread_.join();
  }

  bool wait_open() { return wait([this] { return open_ || failed_; }) && open_; }
  bool failed() {
    std::lock_guard lock(mutex_);
    return failed_;
  }
  void send(const std::string& text) {
    asio::post(io_, [this, text] { connection_->send(text, websocketpp::frame::opcode::text); });
  }
  // The next message that satisfies `match`, skipping others; nullopt after `timeout`.
  std::optional<Received> next(const std::function<bool(const Received&)>& match,
                               std::chrono::milliseconds timeout = 5s) {
    std::optional<Received> found;
    wait(timeout, [&] {
      while (!received_.empty()) {
        Received r = std::move(received_.front());
        received_.pop_front();
        if (match(r)) {
          found = std::move(r);
          return true;
        }
      }
      return false;
    });
    return found;
  }
  std::optional<json> next_text(const std::string& op) {
    const auto r = next([&](const Received& m) { return !m.binary && json::parse(m.payload)["op"] == op; });
    return r ? std::optional<json>(json::parse(r->payload)) : std::nullopt;
  }
  // Forgets what came so far.
  void drain() {
    notify([this] { received_.clear(); });
  }
  void stall() { notify([this] { stalled_ = true; }); }
  void release() { notify([this] { stalled_ = false; }); }

 private:
  using Client = websocketpp::client<websocketpp::config::asio_client>;
  template <class F>
  void notify(F f) {
    std::lock_guard lock(mutex_);
    f();
    changed_.notify_all();
  }
  template <class Pred>
  bool wait(Pred pred) {
    return wait(5s, pred);
  }
  template <class Pred>
  bool wait(std::chrono::milliseconds timeout, Pred pred) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, pred);
  }

  asio::io_context io_;
  Client client_;
  Client::connection_ptr connection_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Received> received_;
  bool open_ = false, failed_ = false, stalled_ = false;
  std::thread thread_;
};

// The advertised channel of `topic`.
json channel_of(const json& advertise, const std::string& topic) {
  for (const json& c : advertise["channels"])
    if (c["topic"] == topic) return c;
  return {};
}

int listening_port(const std::string& log) {
  std::smatch m;
  return std::regex_search(log, m, std::regex("foxglove_bridge listening on ws://127\\.0\\.0\\.1:(\\d+)"))
             ? std::stoi(m[1])
             : -1;
}

msg::Pose pose_at(double x, double y) {
  msg::Pose pose;
  pose.mutable_header()->set_frame_id("W");
  pose.mutable_position()->set_x(x);
  pose.mutable_position()->set_y(y);
  pose.mutable_orientation()->set_w(1);
  return pose;
}

// --- the protocol's framing -------------------------------------------------------------------------------------

TEST(FoxgloveProtocol, MessageDataFrameIsOpcodeSubscriptionStampPayloadLittleEndian) {
  const std::string frame = message_data_frame(0x01020304u, 0x1122334455667788ull, "abc");
  ASSERT_EQ(frame.size(), 1u + 4 + 8 + 3);
  EXPECT_EQ(frame[0], 0x01);
  EXPECT_EQ(read_le(frame, 1, 4), 0x01020304u);
  EXPECT_EQ(static_cast<uint8_t>(frame[1]), 0x04);  // least significant byte first
  EXPECT_EQ(read_le(frame, 5, 8), 0x1122334455667788ull);
  EXPECT_EQ(frame.substr(13), "abc");
}

TEST(FoxgloveProtocol, TimeFrameIsOpcodeTwoAndStamp) {
  const std::string frame = time_frame(123456789012ull);
  ASSERT_EQ(frame.size(), 9u);
  EXPECT_EQ(frame[0], 0x02);
  EXPECT_EQ(read_le(frame, 1, 8), 123456789012ull);
}

TEST(FoxgloveProtocol, ServerInfoHasTheTimeCapabilityAndASession) {
  const json info = json::parse(server_info_json("pushflow live", "s1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "pushflow live");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  EXPECT_TRUE(info["supportedEncodings"].is_array());
  EXPECT_TRUE(info["metadata"].is_object());
  EXPECT_EQ(info["sessionId"], "s1");
}

TEST(FoxgloveProtocol, AdvertisedProtobufSchemaIsABase64FileDescriptorSetHoldingTheMessage) {
  Channel image{3, "/camera/image", "protobuf", "foxglove.CompressedImage", "protobuf", ""};
  google::protobuf::FileDescriptorSet files;
  google::protobuf::Timestamp::descriptor()->file()->CopyTo(files.add_file());
  foxglove::CompressedImage::descriptor()->file()->CopyTo(files.add_file());
  image.schema = files.SerializeAsString();
  Channel metrics{4, "/metrics", "json", "pushflow.LiveMetrics", "jsonschema", R"({"type":"object"})"};
  const json advertise = json::parse(advertise_json({image, metrics}));
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 2u);
  const json& c = advertise["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["encoding"], "protobuf");
  EXPECT_EQ(c["schemaEncoding"], "protobuf");
  google::protobuf::FileDescriptorSet decoded;
  ASSERT_TRUE(decoded.ParseFromString(websocketpp::base64_decode(c["schema"].get<std::string>())));
  google::protobuf::DescriptorPool pool;
  for (const auto& file : decoded.file()) ASSERT_NE(pool.BuildFile(file), nullptr) << file.name();
  const google::protobuf::Descriptor* message = pool.FindMessageTypeByName("foxglove.CompressedImage");
  ASSERT_NE(message, nullptr);
  EXPECT_EQ(message->FindFieldByName("data")->number(), 2);
  EXPECT_EQ(message->FindFieldByName("frame_id")->number(), 4);
  EXPECT_EQ(advertise["channels"][1]["schema"], R"({"type":"object"})");  // JSON Schema as text
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  ClientOp op;
  ASSERT_TRUE(parse_client_op(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2},{"id":8,"channelId":0}]})",
                              &op).ok());
  EXPECT_EQ(op.kind, ClientOp::Kind::kSubscribe);
  ASSERT_EQ(op.subscriptions.size(), 2u);
  EXPECT_EQ(op.subscriptions[0].id, 7u);
  EXPECT_EQ(op.subscriptions[0].channel_id, 2u);
  ASSERT_TRUE(parse_client_op(R"({"op":"unsubscribe","subscriptionIds":[7]})", &op).ok());
  EXPECT_EQ(op.kind, ClientOp::Kind::kUnsubscribe);
  EXPECT_EQ(op.subscription_ids, std::vector<uint32_t>{7});
}

TEST(FoxgloveProtocol, RefusesMalformedClientMessagesSayingWhy) {
  ClientOp op;
  const std::pair<const char*, const char*> cases[] = {
      {"{ not json", "not JSON"},
      {"[1, 2]", "no \"op\""},
      {R"({"op": 3})", "no \"op\""},
      {R"({"op":"advertise","channels":[]})", "unsupported op 'advertise'"},
      {R"({"op":"subscribe"})", "'subscriptions' must be an array"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":0}]})", "'id' must be an unsigned"},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", "'channelId' must be an unsigned"},
      {R"({"op":"unsubscribe","subscriptionIds":["a"]})", "must be an unsigned 32-bit"},
  };
  for (const auto& [text, why] : cases) {
    const Status status = parse_client_op(text, &op);
    ASSERT_FALSE(status.ok()) << text;
    EXPECT_NE(status.message().find(why), std::string::npos) << text << " -> " << status.message();
  }
}

// --- the node, with a real client on 127.0.0.1 ------------------------------------------------------------------

class FoxgloveBridgeNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_.set_param("port", int64_t{0});
    ASSERT_TRUE(node_.open(ctx_).ok());
    port_ = listening_port(ctx_.log_text());
    ASSERT_GT(port_, 0) << ctx_.log_text();
  }
  void TearDown() override { EXPECT_TRUE(node_.close(ctx_).ok()); }

  // Subscribes `client` to `topic` as subscription `id` and fires `fire` until a message of it comes.
  std::optional<TestClient::Received> subscribe_and_fire(TestClient& client, const json& advertise,
                                                         const std::string& topic, uint32_t id,
                                                         const std::function<void()>& fire) {
    client.send(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel_of(advertise, topic)["id"]}}}}}
                    .dump());
    for (int attempt = 0; attempt < 200; ++attempt) {  // the subscription reaches the server thread meanwhile
      fire();
      std::this_thread::sleep_for(10ms);
      auto r = client.next([&](const TestClient::Received& m) { return m.binary && m.payload[0] == 0x01; }, 10ms);
      if (r) return r;
    }
    return std::nullopt;
  }

  FoxgloveBridgeNode node_;
  testing::FakeProcessContext ctx_{node_, "live"};
  int port_ = -1;
};

TEST_F(FoxgloveBridgeNodeTest, GreetsWithServerInfoAndAdvertisesEveryTopic) {
  TestClient client(port_);
  ASSERT_TRUE(client.wait_open());
  const auto info = client.next_text("serverInfo");
  ASSERT_TRUE(info);
  EXPECT_EQ((*info)["name"], "pushflow live");
  const auto advertise = client.next_text("advertise");
  ASSERT_TRUE(advertise);
  for (const char* topic : {"/camera/image", "/camera/annotations", "/scene", "/tf", "/metrics", "/pushflow/estimate",
                            "/pushflow/truth", "/pushflow/prediction", "/pushflow/robot_pose"})
    EXPECT_FALSE(channel_of(*advertise, topic).is_null()) << topic;
  EXPECT_EQ(channel_of(*advertise, "/camera/image")["schemaName"], "foxglove.CompressedImage");
  EXPECT_EQ(channel_of(*advertise, "/metrics")["encoding"], "json");
}

TEST_F(FoxgloveBridgeNodeTest, RefusesAClientWithoutTheSubprotocol) {
  TestClient client(port_, /*offer_subprotocol=*/false);
  EXPECT_FALSE(client.wait_open());
}

TEST_F(FoxgloveBridgeNodeTest, SendsASubscribedPoseAsMessageDataWithItsStamp) {
  TestClient client(port_);
  ASSERT_TRUE(client.wait_open());
  const auto advertise = client.next_text("advertise");
  ASSERT_TRUE(advertise);
  const int64_t stamp = 1'500'000'000;
  const auto frame = subscribe_and_fire(client, *advertise, "/pushflow/robot_pose", 42, [&] {
    ctx_.clear_inputs();
    ctx_.set_stamp_ns(stamp);
    ctx_.set_input("robot_pose", pose_at(1.25, -0.5), stamp);
    ASSERT_TRUE(ctx_.fire(node_).ok());
  });
  ASSERT_TRUE(frame);
  EXPECT_EQ(read_le(frame->payload, 1, 4), 42u);
  EXPECT_EQ(read_le(frame->payload, 5, 8), static_cast<uint64_t>(stamp));
  msg::Pose pose;
  ASSERT_TRUE(pose.ParseFromString(frame->payload.substr(13)));
  EXPECT_DOUBLE_EQ(pose.position().x(), 1.25);
  EXPECT_DOUBLE_EQ(pose.position().y(), -0.5);

  // After unsubscribing (and the messages of the firings before have come), nothing more comes for it.
  client.send(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  std::this_thread::sleep_for(200ms);
  client.drain();
  ctx_.set_input("robot_pose", pose_at(2, 0), stamp + 1);
  ASSERT_TRUE(ctx_.fire(node_).ok());
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(client.next([](const TestClient::Received& m) { return m.binary && m.payload[0] == 0x01; }, 200ms));
}

TEST_F(FoxgloveBridgeNodeTest, EncodesAJpegOfTheFrameForAnImageSubscriber) {
  TestClient client(port_);
  ASSERT_TRUE(client.wait_open());
  const auto advertise = client.next_text("advertise");
  ASSERT_TRUE(advertise);
  ImageFrame frame;
  frame.pixels = cv::Mat(36, 64, CV_8UC3, cv::Scalar(255, 0, 0));  // red in RGB
  const auto message = subscribe_and_fire(client, *advertise, "/camera/image", 1, [&] {
    ctx_.clear_inputs();
    ctx_.set_input("image", frame, 100);
    ASSERT_TRUE(ctx_.fire(node_).ok());
  });
  ASSERT_TRUE(message);
  foxglove::CompressedImage image;
  ASSERT_TRUE(image.ParseFromString(message->payload.substr(13)));
  EXPECT_EQ(image.format(), "jpeg");
  const std::vector<uchar> bytes(image.data().begin(), image.data().end());
  const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_EQ(bgr.size(), cv::Size(64, 36));
  const cv::Vec3b centre = bgr.at<cv::Vec3b>(18, 32);
  EXPECT_GT(centre[2], 200);  // red stays red: the RGB frame was turned BGR for the encoder
  EXPECT_LT(centre[0], 50);
}

TEST_F(FoxgloveBridgeNodeTest, AnswersMalformedAndUnknownMessagesWithAnErrorStatusAndGoesOn) {
  TestClient client(port_);
  ASSERT_TRUE(client.wait_open());
  const auto advertise = client.next_text("advertise");
  ASSERT_TRUE(advertise);
  for (const char* bad : {"{ not json", R"({"op":"getParameters","parameterNames":[]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})",
                          R"({"op":"unsubscribe","subscriptionIds":[5]})"}) {
    client.send(bad);
    const auto status = client.next_text("status");
    ASSERT_TRUE(status) << bad;
    EXPECT_EQ((*status)["level"], 2) << bad;
    EXPECT_FALSE((*status)["message"].get<std::string>().empty());
  }
  // The connection still serves.
  const auto frame = subscribe_and_fire(client, *advertise, "/pushflow/estimate", 9, [&] {
    ctx_.clear_inputs();
    ctx_.set_input("estimate", pose_at(3, 0), 5);
    ASSERT_TRUE(ctx_.fire(node_).ok());
  });
  EXPECT_TRUE(frame);
}

TEST_F(FoxgloveBridgeNodeTest, APortInUseFailsOpenNamingAddressAndPort) {
  FoxgloveBridgeNode second;
  testing::FakeProcessContext ctx(second, "live2");
  ctx.set_param("port", int64_t{port_});
  const Status status = second.open(ctx);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("127.0.0.1:" + std::to_string(port_)), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("'port'"), std::string::npos) << status.message();
}

TEST_F(FoxgloveBridgeNodeTest, RecordsClientsAndDropsAtClose) {
  {
    TestClient a(port_), b(port_);
    ASSERT_TRUE(a.wait_open());
    ASSERT_TRUE(b.wait_open());
    ASSERT_TRUE(a.next_text("advertise"));
    ASSERT_TRUE(b.next_text("advertise"));
  }
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_EQ(ctx_.metrics().at("live_clients_max"), 2);
  EXPECT_EQ(ctx_.metrics().at("live_dropped_messages"), 0);
  EXPECT_NE(ctx_.log_text().find("2 clients at most"), std::string::npos) << ctx_.log_text();
  ASSERT_TRUE(node_.open(ctx_).ok());  // for TearDown's close
}

// --- the server's drop policy and churn -------------------------------------------------------------------------

Channel blob_channel() { return {0, "/blob", "json", "blob", "jsonschema", "{}"}; }

TEST(FoxgloveWsServer, DropsAndCountsForAClientThatStopsReadingWithoutHoldingThePublisher) {
  WsServerOptions options;
  options.port = 0;
  options.client_queue_bytes = 256 << 10;
  WsServer server({blob_channel()}, options);
  ASSERT_TRUE(server.start().ok());
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_open());
  ASSERT_TRUE(client.next_text("advertise"));
  client.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})");
  for (int i = 0; i < 500 && !server.subscribed(0); ++i) std::this_thread::sleep_for(2ms);
  ASSERT_TRUE(server.subscribed(0));
  client.stall();
  const auto payload = std::make_shared<const std::string>(64 << 10, 'x');
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 600; ++i) server.publish(0, static_cast<uint64_t>(i), payload);  // 38 MiB, more than sockets hold
  EXPECT_LT(std::chrono::steady_clock::now() - start, 500ms);  // publish only hands over
  for (int i = 0; i < 1000 && server.stats().messages_sent + server.stats().messages_dropped < 600; ++i)
    std::this_thread::sleep_for(5ms);
  const WsServerStats stats = server.stats();
  EXPECT_EQ(stats.messages_sent + stats.messages_dropped, 600u);
  EXPECT_GT(stats.messages_dropped, 0u);
  EXPECT_GT(stats.messages_sent, 0u);
  client.release();
  const auto start_stop = std::chrono::steady_clock::now();
  server.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - start_stop, 3s);
}

TEST(FoxgloveWsServer, SurvivesClientsComingAndGoingWhilePublishing) {
  WsServerOptions options;
  options.port = 0;
  WsServer server({blob_channel()}, options);
  ASSERT_TRUE(server.start().ok());
  std::atomic<bool> publishing{true};
  std::thread publisher([&] {
    const auto payload = std::make_shared<const std::string>(1000, 'y');
    for (uint64_t t = 0; publishing; ++t) {
      server.publish(0, t, payload);
      std::this_thread::sleep_for(100us);
    }
  });
  for (int round = 0; round < 10; ++round) {
    std::vector<std::unique_ptr<TestClient>> clients;
    for (int i = 0; i < 5; ++i) {
      clients.push_back(std::make_unique<TestClient>(server.port()));
      if (i % 2 == 0) clients.back()->send(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":0}]})");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(round % 3 * 10));
  }
  publishing = false;
  publisher.join();
  EXPECT_GE(server.stats().clients_max, 1);
  server.stop();
  EXPECT_EQ(server.stats().clients, 0);
}

}  // namespace
}  // namespace pushflow::foxglove_bridge
