#pragma once
// MCAP, the container of ROS 2 bags and Foxglove recordings, written and read here after its public specification
// (version 0). A file is
//
//   magic  Header  Data: [Chunk (Schema, Channel, Message records, compressed)  Message Index per channel]...  Data End
//          Summary: Schema... Channel... Chunk Index... Statistics   Summary Offset per group   Footer  magic
//
// Every record is <opcode u8><content length u64><content>; integers are little-endian, strings and maps carry a u32
// byte length. The types below are the records this project writes and reads.

#include <cstdint>
#include <map>
#include <string>

namespace pushflow::mcap {

inline constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes, at both ends of a file
inline constexpr size_t kMagicSize = 8;

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Chunk compression: the names are the format's ("" is none).
enum class Compression { kNone, kZstd, kLz4 };
const char* compression_name(Compression c);

struct Schema {
  uint16_t id = 0;
  std::string name;      // e.g. "pushflow.msg.Pose"
  std::string encoding;  // e.g. "protobuf": data is a serialized google.protobuf.FileDescriptorSet
  std::string data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "protobuf"
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;  // ns: the graph time the message was recorded at (its packet's stamp)
  uint64_t publish_time = 0;
  std::string data;
};

}  // namespace pushflow::mcap
