#include "mcap_player_node.h"

#include <mcap/writer.h>
#include <message_schema/message_schema.h>

#include <gtest/gtest.h>

#include <pushflow/image.h>
#include <pushflow/testing/fake_process_context.h>

#include <filesystem>
#include <fstream>

namespace pushflow::mcap_player {
namespace {

using pushflow::testing::FakeProcessContext;

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

std::string pose_bytes(double x, int64_t stamp_ns) {
  msg::Pose p;
  p.mutable_header()->set_stamp_ns(stamp_ns);
  p.mutable_position()->set_x(x);
  p.mutable_orientation()->set_w(1);
  return p.SerializeAsString();
}

// A recording as mcap_recorder writes one: poses on /estimate/object_pose every 10 ms, a command every 25 ms (out
// of step with the poses, so chunks overlap in time), and a channel no port plays.
void write_recording(const std::string& path, bool close = true, const std::string& pose_schema = "pushflow.msg.Pose") {
  mcap::WriterOptions options;
  options.chunk_size = 2048;
  std::unique_ptr<mcap::Writer> w;
  ASSERT_TRUE(mcap::Writer::open(path, options, &w).ok());
  const auto* pose = msg::Pose::descriptor();
  const auto* control = msg::Control::descriptor();
  const uint16_t ps = w->add_schema(pose_schema, "protobuf", message_schema::file_descriptor_set(*pose));
  const uint16_t cs = w->add_schema(control->full_name(), "protobuf", message_schema::file_descriptor_set(*control));
  const uint16_t poses = w->add_channel(ps, "/estimate/object_pose", "protobuf");
  const uint16_t commands = w->add_channel(cs, "/cmd_vel", "protobuf");
  const uint16_t other = w->add_channel(ps, "/somebody/else", "protobuf");
  for (int i = 0; i < 100; ++i) {
    const int64_t t = 10'000'000 * int64_t{i};
    ASSERT_TRUE(w->write(poses, static_cast<uint64_t>(t), pose_bytes(0.01 * i, t)).ok());
    if (i % 5 == 2) {
      msg::Control c;
      c.set_v(0.1 * i);
      // Written late: stamped 12 ms before the pose just written, as a slower stream's packet arrives after.
      ASSERT_TRUE(w->write(commands, static_cast<uint64_t>(t - 12'000'000), c.SerializeAsString()).ok());
    }
    ASSERT_TRUE(w->write(other, static_cast<uint64_t>(t), pose_bytes(-1, t)).ok());
  }
  if (close) {
    ASSERT_TRUE(w->close().ok());
  } else {
    w.release();  // a recorder killed mid-run
  }
}

TEST(McapPlayer, PlaysEachTopicOnItsPortInLogTimeOrderAtTheRecordedStamps) {
  const std::string path = temp_path("play.mcap");
  write_recording(path);
  McapPlayerNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  ASSERT_TRUE(node.open(ctx).ok());
  ASSERT_TRUE(ctx.run_source(node, 10'000'000'000).ok());
  const auto poses = ctx.outputs<msg::Pose>("estimate");
  ASSERT_EQ(poses.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(poses[i].first, 10'000'000 * int64_t{i});
    EXPECT_DOUBLE_EQ(poses[i].second->position().x(), 0.01 * i);
  }
  const auto commands = ctx.outputs<msg::Control>("cmd_vel");
  ASSERT_EQ(commands.size(), 20u);
  for (size_t i = 1; i < commands.size(); ++i) EXPECT_GT(commands[i].first, commands[i - 1].first);
  EXPECT_EQ(commands[0].first, 8'000'000);
  EXPECT_NE(ctx.log_text().find("no port plays '/somebody/else'"), std::string::npos) << ctx.log_text();
  EXPECT_FALSE(ctx.next_tick_ns());  // the stream has ended
}

TEST(McapPlayer, ARecordingCutShortPlaysItsCompleteChunksWithAWarning) {
  const std::string path = temp_path("killed.mcap");
  write_recording(path, /*close=*/false);
  McapPlayerNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  ASSERT_TRUE(node.open(ctx).ok());
  EXPECT_NE(ctx.log_text().find("has no summary (a recording cut short)"), std::string::npos) << ctx.log_text();
  ASSERT_TRUE(ctx.run_source(node, 10'000'000'000).ok());
  const auto poses = ctx.outputs<msg::Pose>("estimate");
  EXPECT_GT(poses.size(), 80u);
  EXPECT_LT(poses.size(), 100u);
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(poses[i].first, 10'000'000 * static_cast<int64_t>(i));
}

TEST(McapPlayer, RefusesATopicOfAnotherSchemaNamingTopicAndPort) {
  const std::string path = temp_path("wrong_schema.mcap");
  write_recording(path, true, "pushflow.msg.Scalar");
  McapPlayerNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  const Status s = node.open(ctx);
  EXPECT_NE(s.message().find("topic '/estimate/object_pose' holds protobuf messages of schema pushflow.msg.Scalar, "
                             "but port estimate plays pushflow.msg.Pose"),
            std::string::npos)
      << s.message();
}

TEST(McapPlayer, RefusesWhatIsNotAnMcapFile) {
  const std::string path = temp_path("not.mcap");
  std::ofstream(path) << "#ROSBAG V2.0\n";
  McapPlayerNode node;
  FakeProcessContext ctx(node);
  ctx.set_param("path", path);
  const Status s = node.open(ctx);
  EXPECT_NE(s.message().find("path: '" + path + "' is not an MCAP file"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace pushflow::mcap_player
