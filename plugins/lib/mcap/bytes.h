#pragma once
// Little-endian encoding of MCAP's fields, and the chunk compressions (zstd and LZ4 frames, from Debian's libzstd
// and liblz4). Private to the library.

#include "mcap/format.h"

#include <pushflow/status.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

namespace pushflow::mcap {

// Appends fields to a byte string.
class Bytes {
 public:
  std::string& str() { return s_; }
  Bytes& u8(uint8_t v) { return raw(&v, 1); }
  Bytes& u16(uint16_t v) { return raw(&v, 2); }
  Bytes& u32(uint32_t v) { return raw(&v, 4); }
  Bytes& u64(uint64_t v) { return raw(&v, 8); }
  Bytes& string(std::string_view v) {
    u32(static_cast<uint32_t>(v.size()));
    s_.append(v);
    return *this;
  }
  Bytes& map(const std::map<std::string, std::string>& m) {
    Bytes entries;
    for (const auto& [k, v] : m) entries.string(k).string(v);
    return string(entries.s_);
  }
  // <opcode><u64 length><content>
  static std::string record(Opcode op, const std::string& content) {
    Bytes b;
    b.u8(op).u64(content.size());
    b.s_.append(content);
    return b.s_;
  }

 private:
  Bytes& raw(const void* p, size_t n) {  // the hosts this builds for are little-endian
    s_.append(static_cast<const char*>(p), n);
    return *this;
  }
  std::string s_;
};

// Reads fields from a byte string; any read past the end sets failed() and yields zeros.
class Fields {
 public:
  explicit Fields(std::string_view s) : s_(s) {}
  bool failed() const { return failed_; }
  size_t left() const { return s_.size() - at_; }
  uint8_t u8() { return num<uint8_t>(); }
  uint16_t u16() { return num<uint16_t>(); }
  uint32_t u32() { return num<uint32_t>(); }
  uint64_t u64() { return num<uint64_t>(); }
  std::string_view bytes(uint64_t n) {
    if (n > left()) {
      failed_ = true;
      at_ = s_.size();
      return {};
    }
    std::string_view v = s_.substr(at_, n);
    at_ += n;
    return v;
  }
  std::string string() { return std::string(bytes(u32())); }
  std::map<std::string, std::string> string_map() {
    Fields entries(bytes(u32()));
    std::map<std::string, std::string> m;
    while (entries.left() > 0 && !entries.failed()) {
      std::string k = entries.string();
      m[k] = entries.string();
    }
    failed_ |= entries.failed();
    return m;
  }
  std::string_view rest() { return bytes(left()); }

 private:
  template <class T>
  T num() {
    T v{};
    std::string_view b = bytes(sizeof(T));
    if (b.size() == sizeof(T)) std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }
  std::string_view s_;
  size_t at_ = 0;
  bool failed_ = false;
};

inline constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;  // what a reader allocates for one chunk, at most

uint32_t crc32(uint32_t crc, std::string_view bytes);  // zlib's CRC-32, continued from `crc` (0 to start)

Status compress(Compression c, int zstd_level, const std::string& in, std::string* out);
// `name` is the chunk's compression field; `size` its uncompressed size.
Status decompress(const std::string& name, std::string_view in, uint64_t size, std::string* out);

}  // namespace pushflow::mcap
