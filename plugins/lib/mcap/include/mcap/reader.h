#pragma once
// Reads an MCAP file chunk by chunk. A complete file is read through its summary (schemas, channels, chunk index).
// A file without one (a recording cut off by SIGKILL or a full disk) is scanned from the start instead: every
// complete chunk is recovered, and what follows the last of them is reported as dropped. Chunk CRCs are checked.
// Messages outside chunks are not read (this project's writer never writes them): such a file is refused by name.

#include "mcap/format.h"

#include <pushflow/status.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushflow::mcap {

struct ChunkInfo {
  uint64_t offset = 0;  // of the Chunk record, from the start of the file
  uint64_t length = 0;  // the whole record
  uint64_t start_time = 0, end_time = 0;
};

struct Contents {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<ChunkInfo> chunks;  // in file order
  bool complete = false;          // read through the summary; false: recovered by scanning
  uint64_t dropped_bytes = 0;     // a recovered file: bytes after the last complete record
  std::map<uint16_t, uint64_t> channel_message_counts;  // complete files: from the statistics
};

class Reader {
 public:
  static Status open(const std::string& path, std::unique_ptr<Reader>* reader);
  const Contents& contents() const { return contents_; }
  const std::string& path() const { return path_; }
  // The messages of chunk `index` of contents().chunks, in file order.
  Status read_chunk(size_t index, std::vector<Message>* messages);

 private:
  Reader(std::string path, uint64_t size) : path_(std::move(path)), size_(size) {}
  Status read_at(uint64_t offset, uint64_t length, std::string* bytes);
  Status read_summary(bool* found);
  Status scan();
  Status chunk_records(const ChunkInfo& chunk, std::string* records);

  std::string path_;
  uint64_t size_ = 0;
  std::ifstream file_;
  Contents contents_;
};

}  // namespace pushflow::mcap
