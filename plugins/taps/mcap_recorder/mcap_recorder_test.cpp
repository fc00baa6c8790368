#include "mcap_recorder_node.h"

#include <mcap/reader.h>

#include <gtest/gtest.h>

#include <pushflow/image.h>
#include <pushflow/testing/fake_process_context.h>

#include <google/protobuf/descriptor.pb.h>

#include <filesystem>

namespace pushflow::mcap_recorder {
namespace {

using pushflow::testing::FakeProcessContext;

std::string temp_path(const std::string& name) {
  const std::string p = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::filesystem::remove(p);
  return p;
}

msg::Pose pose_at(double x) {
  msg::Pose p;
  p.mutable_header()->set_frame_id("W");
  p.set_child_frame_id("O");
  p.mutable_position()->set_x(x);
  p.mutable_orientation()->set_w(1);
  return p;
}

// Fires the node once with one packet on `port`, as an ANY input fires it.
template <class T>
void fire_with(McapRecorderNode& node, FakeProcessContext& ctx, const std::string& port, T value, int64_t t) {
  ctx.clear_inputs();
  ctx.set_stamp_ns(t);
  ctx.set_input(port, std::move(value), t);
  ASSERT_TRUE(ctx.fire(node).ok());
}

TEST(McapRecorder, WritesEachStreamAsAProtobufChannelWithItsSchema) {
  const std::string path = temp_path("streams.mcap");
  McapRecorderNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  ctx.set_param("estimate_topic", std::string("/my/estimate"));
  ctx.set_param("chunk_size", int64_t{4096});
  ASSERT_TRUE(node.open(ctx).ok());
  ImageFrame frame;
  frame.pixels = cv::Mat(36, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  frame.camera.set_fx(500);
  for (int i = 0; i < 20; ++i) {
    fire_with(node, ctx, "image", frame, 1'000'000 * i);
    fire_with(node, ctx, "estimate", pose_at(0.1 * i), 1'000'000 * i + 10);
  }
  msg::Control stop;
  stop.set_final(true);
  fire_with(node, ctx, "cmd_vel", stop, 30'000'000);
  ASSERT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("mcap_messages"), 41);

  std::unique_ptr<mcap::Reader> r;
  ASSERT_TRUE(mcap::Reader::open(path, &r).ok());
  const mcap::Contents& c = r->contents();
  EXPECT_TRUE(c.complete);
  ASSERT_EQ(c.channels.size(), 3u);
  std::map<std::string, const mcap::Channel*> by_topic;
  for (const auto& [id, ch] : c.channels) by_topic[ch.topic] = &ch;
  ASSERT_TRUE(by_topic.count("/camera/image") && by_topic.count("/my/estimate") && by_topic.count("/cmd_vel"));
  const mcap::Channel& estimate = *by_topic["/my/estimate"];
  EXPECT_EQ(estimate.message_encoding, "protobuf");
  EXPECT_EQ(estimate.metadata.at("port"), "estimate");
  EXPECT_EQ(c.schemas.at(estimate.schema_id).name, "pushflow.msg.Pose");
  EXPECT_EQ(c.schemas.at(by_topic["/camera/image"]->schema_id).name, "pushflow.msg.Image");
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(c.schemas.at(estimate.schema_id).data));
  EXPECT_EQ(set.file(set.file_size() - 1).name(), "pushflow/messages.proto");
  EXPECT_EQ(c.channel_message_counts.at(estimate.id), 20u);
  EXPECT_GT(c.chunks.size(), 3u);  // 20 frames of 7 kB in 4 kB chunks

  std::vector<mcap::Message> all, chunk;
  for (size_t i = 0; i < c.chunks.size(); ++i) {
    ASSERT_TRUE(r->read_chunk(i, &chunk).ok());
    all.insert(all.end(), chunk.begin(), chunk.end());
  }
  ASSERT_EQ(all.size(), 41u);
  EXPECT_EQ(all[3].channel_id, estimate.id);
  EXPECT_EQ(all[3].log_time, 1'000'010u);
  msg::Pose read;
  ASSERT_TRUE(read.ParseFromString(all[3].data));
  EXPECT_DOUBLE_EQ(read.position().x(), 0.1);
  EXPECT_EQ(read.header().stamp_ns(), 0);  // as the packet carried it: the fake does not stamp inputs
  msg::Image image;
  ASSERT_TRUE(image.ParseFromString(all[0].data));
  EXPECT_EQ(image.width(), 64u);
  EXPECT_EQ(image.camera().fx(), 500);
}

TEST(McapRecorder, RefusesAnExistingFileUnlessOverwrite) {
  const std::string path = temp_path("exists.mcap");
  std::ofstream(path) << "kept";
  McapRecorderNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  Status s = node.open(ctx);
  EXPECT_NE(s.message().find("path '" + path + "' already exists"), std::string::npos) << s.message();
  ctx.set_param("overwrite", true);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(node.close(ctx).ok());
  std::unique_ptr<mcap::Reader> r;
  EXPECT_TRUE(mcap::Reader::open(path, &r).ok());
}

TEST(McapRecorder, AFolderThatDoesNotExistIsNamed) {
  McapRecorderNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", std::string("/no/such/folder/run.mcap"));
  Status s = node.open(ctx);
  EXPECT_NE(s.message().find("cannot create '/no/such/folder/run.mcap'"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::mcap_recorder
