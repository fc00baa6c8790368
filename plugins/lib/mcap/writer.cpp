#include "mcap/writer.h"

#include "bytes.h"

#include <cerrno>
#include <cstring>

namespace pushflow::mcap {
namespace {

// The content of a Schema or Channel record, as the chunk that introduces it and the summary both hold it.
std::string schema_content(const Schema& x) {
  Bytes b;
  b.u16(x.id).string(x.name).string(x.encoding).string(x.data);
  return b.str();
}

std::string channel_content(const Channel& x) {
  Bytes b;
  b.u16(x.id).u16(x.schema_id).string(x.topic).string(x.message_encoding).map(x.metadata);
  return b.str();
}

}  // namespace

Status Writer::open(const std::string& path, const WriterOptions& options, std::unique_ptr<Writer>* writer) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return Status::Error("cannot create '" + path + "': " + std::strerror(errno));
  writer->reset(new Writer(file, path, options));
  Bytes header;
  header.string(options.profile).string(options.library);
  Status s = (*writer)->put(std::string(kMagic, kMagicSize) + Bytes::record(kHeader, header.str()));
  if (!s.ok()) writer->reset();
  return s;
}

Writer::Writer(std::FILE* file, std::string path, const WriterOptions& options)
    : file_(file), path_(std::move(path)), options_(options) {}

Writer::~Writer() {
  if (file_) (void)close();
}

Status Writer::put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    return Status::Error("cannot write '" + path_ + "': " + std::strerror(errno));
  offset_ += bytes.size();
  data_crc_ = crc32(data_crc_, bytes);
  return Status::Ok();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  schemas_.push_back({static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data});
  chunk_ += Bytes::record(kSchema, schema_content(schemas_.back()));
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  channels_.push_back({static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata});
  chunk_ += Bytes::record(kChannel, channel_content(channels_.back()));
  return channels_.back().id;
}

Status Writer::write(uint16_t channel_id, uint64_t log_time, std::string_view data) {
  if (!file_) return Status::Error("'" + path_ + "' is closed");
  if (channel_id == 0 || channel_id > channels_.size())
    return Status::Error("no channel " + std::to_string(channel_id) + " in '" + path_ + "'");
  const uint64_t count = channel_counts_[channel_id]++;
  chunk_messages_[channel_id].emplace_back(log_time, chunk_.size());
  Bytes b;
  b.u16(channel_id).u32(static_cast<uint32_t>(count)).u64(log_time).u64(log_time);
  b.str().append(data);
  chunk_ += Bytes::record(kMessage, b.str());
  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time) : log_time;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time) : log_time;
  chunk_has_messages_ = true;
  start_time_ = message_count_ ? std::min(start_time_, log_time) : log_time;
  end_time_ = message_count_ ? std::max(end_time_, log_time) : log_time;
  ++message_count_;
  return chunk_.size() >= options_.chunk_size ? flush_chunk() : Status::Ok();
}

Status Writer::flush_chunk() {
  if (chunk_.empty()) return Status::Ok();
  std::string compressed;
  PF_RETURN_IF_ERROR(compress(options_.compression, options_.zstd_level, chunk_, &compressed)
                         .prepend("'" + path_ + "': "));
  ChunkIndex index{};
  index.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  index.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  index.offset = offset_;
  index.compressed_size = compressed.size();
  index.uncompressed_size = chunk_.size();
  Bytes chunk;
  chunk.u64(index.start_time).u64(index.end_time).u64(chunk_.size()).u32(crc32(0, chunk_));
  chunk.string(compression_name(options_.compression)).u64(compressed.size());
  chunk.str() += compressed;
  std::string out = Bytes::record(kChunk, chunk.str());
  index.length = out.size();
  for (const auto& [channel, entries] : chunk_messages_) {
    index.message_index_offsets[channel] = index.offset + out.size();
    Bytes records;
    for (const auto& [time, at] : entries) records.u64(time).u64(at);
    Bytes message_index;
    message_index.u16(channel).string(records.str());
    out += Bytes::record(kMessageIndex, message_index.str());
  }
  index.message_index_length = out.size() - index.length;
  PF_RETURN_IF_ERROR(put(out));
  // Whole chunks reach the file at once: a process killed later leaves them readable.
  if (std::fflush(file_) != 0) return Status::Error("cannot write '" + path_ + "': " + std::strerror(errno));
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
  chunk_has_messages_ = false;
  return Status::Ok();
}

Status Writer::close() {
  if (!file_) return Status::Ok();
  Status s = flush_chunk();
  if (s.ok()) {
    Bytes data_end;
    data_end.u32(data_crc_);
    s = put(Bytes::record(kDataEnd, data_end.str()));
  }
  // The summary, grouped by opcode, then one Summary Offset per group and the footer.
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Opcode, uint64_t, uint64_t>> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const std::string& r : records) summary += Bytes::record(op, r);
    groups.emplace_back(op, start, summary_start + summary.size() - start);
  };
  std::vector<std::string> schemas, channels, chunks;
  for (const Schema& x : schemas_) schemas.push_back(schema_content(x));
  for (const Channel& x : channels_) channels.push_back(channel_content(x));
  for (const ChunkIndex& x : chunk_indexes_) {
    Bytes offsets;
    for (const auto& [channel, at] : x.message_index_offsets) offsets.u16(channel).u64(at);
    Bytes b;
    b.u64(x.start_time).u64(x.end_time).u64(x.offset).u64(x.length).string(offsets.str());
    b.u64(x.message_index_length).string(compression_name(options_.compression));
    b.u64(x.compressed_size).u64(x.uncompressed_size);
    chunks.push_back(b.str());
  }
  Bytes counts;
  for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
  Bytes statistics;
  statistics.u64(message_count_).u16(static_cast<uint16_t>(schemas_.size()));
  statistics.u32(static_cast<uint32_t>(channels_.size())).u32(0).u32(0);
  statistics.u32(static_cast<uint32_t>(chunk_indexes_.size())).u64(start_time_).u64(end_time_).string(counts.str());
  group(kSchema, schemas);
  group(kChannel, channels);
  group(kChunkIndex, chunks);
  group(kStatistics, {statistics.str()});
  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    Bytes b;
    b.u8(op).u64(start).u64(length);
    summary += Bytes::record(kSummaryOffset, b.str());
  }
  Bytes footer;
  footer.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  summary += footer.str();
  Bytes crc;
  crc.u32(crc32(0, summary));
  summary += crc.str() + std::string(kMagic, kMagicSize);
  if (s.ok()) s = put(summary);
  if (std::fclose(file_) != 0 && s.ok()) s = Status::Error("cannot close '" + path_ + "': " + std::strerror(errno));
  file_ = nullptr;
  return s;
}

}  // namespace pushflow::mcap
