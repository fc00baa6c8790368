#include "mcap/reader.h"
#include "mcap/writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace pushflow::mcap {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(testing::TempDir()) / name).string();
}

// 300 messages on two channels, of 1-3 kB each (a payload that tells them apart), in chunks of 16 kB.
void write_file(const std::string& path, Compression c, bool close = true) {
  std::unique_ptr<Writer> w;
  WriterOptions options;
  options.compression = c;
  options.chunk_size = 16 << 10;
  ASSERT_TRUE(Writer::open(path, options, &w).ok());
  const uint16_t schema = w->add_schema("test.Blob", "protobuf", "descriptor bytes");
  const uint16_t a = w->add_channel(schema, "/a", "protobuf", {{"port", "a"}});
  const uint16_t b = w->add_channel(schema, "/b", "protobuf");
  for (int i = 0; i < 300; ++i) {
    const std::string payload(1000 + 7 * i, static_cast<char>('a' + i % 26));
    ASSERT_TRUE(w->write(i % 3 == 0 ? b : a, 1000 * static_cast<uint64_t>(i), payload).ok());
  }
  if (close) {
    ASSERT_TRUE(w->close().ok());
  } else {
    w.release();  // as a process killed mid-run: what was written stays, nothing is closed (leaks the FILE)
  }
}

std::vector<Message> read_all(Reader& r) {
  std::vector<Message> all, chunk;
  for (size_t i = 0; i < r.contents().chunks.size(); ++i) {
    EXPECT_TRUE(r.read_chunk(i, &chunk).ok());
    all.insert(all.end(), chunk.begin(), chunk.end());
  }
  return all;
}

class Compressions : public testing::TestWithParam<Compression> {};

TEST_P(Compressions, WhatIsWrittenReadsBackThroughTheSummary) {
  const std::string path = temp_path(std::string("round_trip_") + compression_name(GetParam()) + ".mcap");
  write_file(path, GetParam());
  std::unique_ptr<Reader> r;
  ASSERT_TRUE(Reader::open(path, &r).ok());
  const Contents& c = r->contents();
  EXPECT_TRUE(c.complete);
  ASSERT_EQ(c.schemas.size(), 1u);
  EXPECT_EQ(c.schemas.at(1).name, "test.Blob");
  EXPECT_EQ(c.schemas.at(1).data, "descriptor bytes");
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels.at(1).topic, "/a");
  EXPECT_EQ(c.channels.at(1).metadata.at("port"), "a");
  EXPECT_EQ(c.channel_message_counts.at(1), 200u);
  EXPECT_EQ(c.channel_message_counts.at(2), 100u);
  EXPECT_GT(c.chunks.size(), 10u);
  const std::vector<Message> all = read_all(*r);
  ASSERT_EQ(all.size(), 300u);
  for (int i = 0; i < 300; ++i) {
    EXPECT_EQ(all[i].log_time, 1000u * i);
    EXPECT_EQ(all[i].channel_id, i % 3 == 0 ? 2 : 1);
    EXPECT_EQ(all[i].data, std::string(1000 + 7 * i, static_cast<char>('a' + i % 26)));
  }
}

INSTANTIATE_TEST_SUITE_P(Mcap, Compressions,
                         testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4));

TEST(Mcap, CompressionShrinksRepetitiveChunks) {
  write_file(temp_path("none.mcap"), Compression::kNone);
  write_file(temp_path("zstd.mcap"), Compression::kZstd);
  EXPECT_LT(std::filesystem::file_size(temp_path("zstd.mcap")) * 10,
            std::filesystem::file_size(temp_path("none.mcap")));
}

// A recording cut off anywhere keeps every chunk that was written whole before the cut.
TEST(Mcap, AFileCutShortGivesBackItsCompleteChunks) {
  const std::string whole = temp_path("whole.mcap");
  write_file(whole, Compression::kZstd);
  std::unique_ptr<Reader> full;
  ASSERT_TRUE(Reader::open(whole, &full).ok());
  const std::vector<ChunkInfo> chunks = full->contents().chunks;
  ASSERT_GT(chunks.size(), 4u);
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t keep : {size_t{0}, size_t{1}, chunks.size() / 2, chunks.size()}) {
    // Cut inside the chunk after the `keep` complete ones (or in the summary when all are kept).
    const uint64_t cut = keep < chunks.size() ? chunks[keep].offset + chunks[keep].length / 2 : bytes.size() - 20;
    const std::string path = temp_path("cut_" + std::to_string(keep) + ".mcap");
    std::ofstream(path, std::ios::binary) << bytes.substr(0, cut);
    std::unique_ptr<Reader> r;
    ASSERT_TRUE(Reader::open(path, &r).ok()) << keep;
    EXPECT_FALSE(r->contents().complete);
    EXPECT_EQ(r->contents().chunks.size(), keep);
    EXPECT_EQ(r->contents().channels.size(), keep > 0 ? 2u : 0u);
    size_t expected = 0;
    for (size_t i = 0; i < keep; ++i) {
      std::vector<Message> m;
      ASSERT_TRUE(full->read_chunk(i, &m).ok());
      expected += m.size();
    }
    EXPECT_EQ(read_all(*r).size(), expected);
    if (keep < chunks.size()) {
      EXPECT_GT(r->contents().dropped_bytes, 0u);
    }
  }
}

TEST(Mcap, AWriterNeverClosedLeavesItsFlushedChunks) {
  const std::string path = temp_path("killed.mcap");
  write_file(path, Compression::kLz4, /*close=*/false);
  std::unique_ptr<Reader> r;
  ASSERT_TRUE(Reader::open(path, &r).ok());
  EXPECT_FALSE(r->contents().complete);
  const size_t n = read_all(*r).size();
  EXPECT_GT(n, 250u);
  EXPECT_LT(n, 300u);  // the open chunk is lost
}

TEST(Mcap, DamageIsReportedByName) {
  std::unique_ptr<Reader> r;
  const std::string text = temp_path("text.mcap");
  std::ofstream(text) << "not a recording";
  Status s = Reader::open(text, &r);
  EXPECT_NE(s.message().find("is not an MCAP file"), std::string::npos) << s.message();
  s = Reader::open(temp_path("missing.mcap"), &r);
  EXPECT_NE(s.message().find("is not a file"), std::string::npos) << s.message();

  const std::string path = temp_path("flipped.mcap");
  write_file(path, Compression::kNone);
  std::unique_ptr<Reader> good;
  ASSERT_TRUE(Reader::open(path, &good).ok());
  const uint64_t inside = good->contents().chunks[1].offset + 200;
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(inside));
  f.put('#');
  f.close();
  ASSERT_TRUE(Reader::open(path, &r).ok());
  std::vector<Message> m;
  EXPECT_TRUE(r->read_chunk(0, &m).ok());
  s = r->read_chunk(1, &m);
  EXPECT_NE(s.message().find("fails its CRC"), std::string::npos) << s.message();
}

TEST(Mcap, AnEmptyRecordingIsAValidFile) {
  const std::string path = temp_path("empty.mcap");
  std::unique_ptr<Writer> w;
  ASSERT_TRUE(Writer::open(path, {}, &w).ok());
  ASSERT_TRUE(w->close().ok());
  std::unique_ptr<Reader> r;
  ASSERT_TRUE(Reader::open(path, &r).ok());
  EXPECT_TRUE(r->contents().complete);
  EXPECT_TRUE(r->contents().chunks.empty());
}

}  // namespace
}  // namespace pushflow::mcap
