#include "mcap/reader.h"

#include "bytes.h"

#include <filesystem>

namespace pushflow::mcap {
namespace {

constexpr uint64_t kRecordPrefix = 1 + 8;                               // opcode and content length
constexpr uint64_t kFooterRecord = kRecordPrefix + 8 + 8 + 4;           // summary_start, summary_offset_start, crc

Schema parse_schema(Fields f) {
  Schema s;
  s.id = f.u16();
  s.name = f.string();
  s.encoding = f.string();
  s.data = f.string();
  return s;
}

Channel parse_channel(Fields f) {
  Channel c;
  c.id = f.u16();
  c.schema_id = f.u16();
  c.topic = f.string();
  c.message_encoding = f.string();
  c.metadata = f.string_map();
  return c;
}

// A Schema or Channel record into `contents`; false for a record of another kind.
bool add_definition(uint8_t op, std::string_view content, Contents* contents) {
  if (op == kSchema) {
    Schema s = parse_schema(Fields(content));
    contents->schemas[s.id] = std::move(s);
  } else if (op == kChannel) {
    Channel c = parse_channel(Fields(content));
    contents->channels[c.id] = std::move(c);
  } else {
    return false;
  }
  return true;
}

// Calls visit(opcode, content) for each record of `records`; false at a record cut short.
template <class Visit>
bool for_each_record(std::string_view records, Visit visit) {
  Fields f(records);
  while (f.left() > 0) {
    const uint8_t op = f.u8();
    const uint64_t length = f.u64();
    std::string_view content = f.bytes(length);
    if (f.failed()) return false;
    visit(op, content);
  }
  return true;
}

}  // namespace

Status Reader::open(const std::string& path, std::unique_ptr<Reader>* reader) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::Error("'" + path + "' is not a file");
  const uint64_t size = std::filesystem::file_size(path, ec);
  std::unique_ptr<Reader> r(new Reader(path, size));
  r->file_.open(path, std::ios::binary);
  if (!r->file_) return Status::Error("cannot open '" + path + "'");
  std::string magic;
  if (size < kMagicSize || !r->read_at(0, kMagicSize, &magic).ok() || magic != std::string(kMagic, kMagicSize))
    return Status::Error("'" + path + "' is not an MCAP file (no MCAP magic at its start)");
  bool found = false;
  PF_RETURN_IF_ERROR(r->read_summary(&found));
  if (!found) PF_RETURN_IF_ERROR(r->scan());
  *reader = std::move(r);
  return Status::Ok();
}

Status Reader::read_at(uint64_t offset, uint64_t length, std::string* bytes) {
  if (offset > size_ || length > size_ - offset) return Status::Error("'" + path_ + "' ends early");
  bytes->resize(length);
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(offset));
  if (!file_.read(bytes->data(), static_cast<std::streamsize>(length)))
    return Status::Error("cannot read '" + path_ + "'");
  return Status::Ok();
}

// A complete file ends in Footer and magic, and its summary lists the schemas, channels and chunks.
Status Reader::read_summary(bool* found) {
  *found = false;
  if (size_ < 2 * kMagicSize + kFooterRecord) return Status::Ok();
  std::string tail;
  PF_RETURN_IF_ERROR(read_at(size_ - kMagicSize - kFooterRecord, kMagicSize + kFooterRecord, &tail));
  if (tail.substr(kFooterRecord) != std::string(kMagic, kMagicSize)) return Status::Ok();
  Fields footer(std::string_view(tail).substr(0, kFooterRecord));
  if (footer.u8() != kFooter || footer.u64() != kFooterRecord - kRecordPrefix) return Status::Ok();
  const uint64_t summary_start = footer.u64();
  footer.u64();  // summary_offset_start
  const uint32_t summary_crc = footer.u32();
  const uint64_t footer_at = size_ - kMagicSize - kFooterRecord;
  if (summary_start == 0 || summary_start > footer_at) return Status::Ok();
  std::string summary;
  PF_RETURN_IF_ERROR(read_at(summary_start, footer_at - summary_start + kFooterRecord - 4, &summary));
  if (summary_crc != 0 && crc32(0, summary) != summary_crc)
    return Status::Error("'" + path_ + "': the summary's CRC does not match (a damaged file)");
  summary.resize(footer_at - summary_start);
  bool malformed = false;
  const bool whole = for_each_record(summary, [&](uint8_t op, std::string_view content) {
    if (add_definition(op, content, &contents_)) return;
    Fields f(content);
    if (op == kChunkIndex) {
      ChunkInfo c;
      c.start_time = f.u64();
      c.end_time = f.u64();
      c.offset = f.u64();
      c.length = f.u64();
      malformed |= f.failed() || c.offset > size_ || c.length > size_ - c.offset;
      contents_.chunks.push_back(c);
    } else if (op == kStatistics) {
      f.u64();
      f.u16();
      for (int i = 0; i < 4; ++i) f.u32();
      f.u64();
      f.u64();
      Fields counts(f.bytes(f.u32()));
      while (counts.left() > 0 && !counts.failed()) {
        const uint16_t channel = counts.u16();
        contents_.channel_message_counts[channel] = counts.u64();
      }
    }
  });
  if (!whole || malformed) return Status::Error("'" + path_ + "': its summary section is malformed");
  contents_.complete = true;
  *found = true;
  return Status::Ok();
}

// From the start: every complete record, until the Data End or the first record cut short.
Status Reader::scan() {
  uint64_t at = kMagicSize;
  std::string prefix, content;
  while (at < size_) {
    if (!read_at(at, kRecordPrefix, &prefix).ok()) break;
    Fields p(prefix);
    const uint8_t op = p.u8();
    const uint64_t length = p.u64();
    if (length > size_ - at - kRecordPrefix) break;  // cut short
    if (op == kDataEnd) {
      at = size_;
      break;
    }
    if (op == kMessage)
      return Status::Error("'" + path_ + "' holds messages outside chunks, which this reader does not read");
    if (op == kChunk || op == kSchema || op == kChannel) {
      PF_RETURN_IF_ERROR(read_at(at + kRecordPrefix, length, &content));
      if (!add_definition(op, content, &contents_)) {
        Fields f(content);
        ChunkInfo chunk{at, kRecordPrefix + length, f.u64(), f.u64()};
        std::string records;
        if (!chunk_records(chunk, &records).ok()) break;  // a chunk written in part
        for_each_record(records, [&](uint8_t inner, std::string_view r) { add_definition(inner, r, &contents_); });
        contents_.chunks.push_back(chunk);
      }
    }
    at += kRecordPrefix + length;
  }
  contents_.dropped_bytes = size_ - std::min(at, size_);
  return Status::Ok();
}

Status Reader::chunk_records(const ChunkInfo& chunk, std::string* records) {
  std::string content;
  PF_RETURN_IF_ERROR(read_at(chunk.offset, chunk.length, &content));
  Fields f(content);
  if (f.u8() != kChunk) return Status::Error("'" + path_ + "': no chunk at byte " + std::to_string(chunk.offset));
  f.u64();
  f.u64();
  f.u64();
  const uint64_t uncompressed_size = f.u64();
  const uint32_t crc = f.u32();
  const std::string compression = f.string();
  std::string_view compressed = f.bytes(f.u64());
  if (f.failed()) return Status::Error("'" + path_ + "': the chunk at byte " + std::to_string(chunk.offset) + " is cut short");
  PF_RETURN_IF_ERROR(decompress(compression, compressed, uncompressed_size, records)
                         .prepend("'" + path_ + "', chunk at byte " + std::to_string(chunk.offset) + ": "));
  if (crc != 0 && crc32(0, *records) != crc)
    return Status::Error("'" + path_ + "': the chunk at byte " + std::to_string(chunk.offset) +
                         " fails its CRC (a damaged file)");
  return Status::Ok();
}

Status Reader::read_chunk(size_t index, std::vector<Message>* messages) {
  messages->clear();
  if (index >= contents_.chunks.size()) return Status::Error("no chunk " + std::to_string(index));
  std::string records;
  PF_RETURN_IF_ERROR(chunk_records(contents_.chunks[index], &records));
  const bool whole = for_each_record(records, [&](uint8_t op, std::string_view content) {
    if (op != kMessage) return;
    Fields f(content);
    Message m;
    m.channel_id = f.u16();
    m.sequence = f.u32();
    m.log_time = f.u64();
    m.publish_time = f.u64();
    m.data = std::string(f.rest());
    messages->push_back(std::move(m));
  });
  if (!whole)
    return Status::Error("'" + path_ + "': the records of the chunk at byte " +
                         std::to_string(contents_.chunks[index].offset) + " are malformed");
  return Status::Ok();
}

}  // namespace pushflow::mcap
