#pragma once
// Writes an MCAP file: messages go into chunks of about chunk_size bytes, each compressed and written out whole
// (with a message index per channel) as soon as it is full, so a process killed mid-run leaves every complete chunk
// readable (Reader recovers them). close() writes the last chunk and the summary: the schemas, channels, a chunk
// index per chunk, the statistics with per-channel message counts, and the summary offsets.

#include "mcap/format.h"

#include <pushflow/status.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pushflow::mcap {

struct WriterOptions {
  Compression compression = Compression::kZstd;
  uint64_t chunk_size = 1 << 20;  // uncompressed bytes of records a chunk holds before it is written
  int zstd_level = 1;             // ZSTD's fastest regular level
  std::string profile;            // the Header's profile ("" = none)
  std::string library = "pushflow";
};

class Writer {
 public:
  // Creates (or truncates) `path` and writes the magic and the Header.
  static Status open(const std::string& path, const WriterOptions& options, std::unique_ptr<Writer>* writer);
  ~Writer();  // closes a writer not closed yet, dropping the error

  // A schema, and a channel on it; both are written into the current chunk, before any message on them.
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  // A message on a channel added before; publish_time = log_time.
  Status write(uint16_t channel_id, uint64_t log_time, std::string_view data);
  // The last chunk, Data End, the summary and the footer. The file is complete after it.
  Status close();

  const std::string& path() const { return path_; }
  uint64_t message_count() const { return message_count_; }
  uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, message_index_length, compressed_size, uncompressed_size;
    std::map<uint16_t, uint64_t> message_index_offsets;
  };
  Writer(std::FILE* file, std::string path, const WriterOptions& options);
  Status put(const std::string& bytes);
  Status flush_chunk();

  std::FILE* file_;
  std::string path_;
  WriterOptions options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;  // CRC32 of everything before Data End
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<uint16_t, uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;

  // The open chunk: its records, uncompressed, and per channel the (log time, offset) of its messages.
  std::string chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_messages_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
};

}  // namespace pushflow::mcap
