#include "bytes.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

namespace pushflow::mcap {

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "";
}

uint32_t crc32(uint32_t crc, std::string_view bytes) {
  return static_cast<uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

Status compress(Compression c, int zstd_level, const std::string& in, std::string* out) {
  if (c == Compression::kNone) {
    *out = in;
    return Status::Ok();
  }
  if (c == Compression::kZstd) {
    out->resize(ZSTD_compressBound(in.size()));
    const size_t n = ZSTD_compress(out->data(), out->size(), in.data(), in.size(), zstd_level);
    if (ZSTD_isError(n)) return Status::Error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    out->resize(n);
    return Status::Ok();
  }
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = in.size();
  out->resize(LZ4F_compressFrameBound(in.size(), &prefs));
  const size_t n = LZ4F_compressFrame(out->data(), out->size(), in.data(), in.size(), &prefs);
  if (LZ4F_isError(n)) return Status::Error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  out->resize(n);
  return Status::Ok();
}

Status decompress(const std::string& name, std::string_view in, uint64_t size, std::string* out) {
  if (!name.empty() && name != "zstd" && name != "lz4")
    return Status::Error("unsupported chunk compression '" + name + "' (zstd, lz4 or none)");
  // The size comes from the file: it is checked against the frame's own before anything is allocated.
  if (size > kMaxChunkBytes)
    return Status::Error("a chunk of " + std::to_string(size) + " bytes uncompressed (more than 1 GiB)");
  if (name.empty() && in.size() != size) return Status::Error("an uncompressed chunk's size does not match its header");
  if (name == "zstd") {
    const unsigned long long frame = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame == ZSTD_CONTENTSIZE_ERROR) return Status::Error("zstd: the chunk is not a zstd frame");
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != size)
      return Status::Error("zstd: the chunk's frame holds another size than its header says");
  }
  if (name == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return Status::Error("lz4: no context");
    LZ4F_frameInfo_t info{};
    size_t header = in.size();
    const size_t r = LZ4F_getFrameInfo(ctx, &info, in.data(), &header);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(r)) return Status::Error(std::string("lz4: ") + LZ4F_getErrorName(r));
    if (info.contentSize != 0 && info.contentSize != size)
      return Status::Error("lz4: the chunk's frame holds another size than its header says");
  }
  out->resize(size);
  if (name.empty()) {
    out->assign(in);
    return Status::Ok();
  }
  if (name == "zstd") {
    const size_t n = ZSTD_decompress(out->data(), out->size(), in.data(), in.size());
    if (ZSTD_isError(n)) return Status::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != size) return Status::Error("zstd: the chunk decompresses to another size than its header says");
    return Status::Ok();
  }
  if (name == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return Status::Error("lz4: no context");
    size_t at_in = 0, at_out = 0, hint = 1;
    while (hint != 0 && at_in < in.size()) {
      size_t src = in.size() - at_in, dst = out->size() - at_out;
      hint = LZ4F_decompress(ctx, out->data() + at_out, &dst, in.data() + at_in, &src, nullptr);
      if (LZ4F_isError(hint)) {
        LZ4F_freeDecompressionContext(ctx);
        return Status::Error(std::string("lz4: ") + LZ4F_getErrorName(hint));
      }
      at_in += src;
      at_out += dst;
      if (src == 0 && dst == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (at_out != size) return Status::Error("lz4: the chunk decompresses to another size than its header says");
    return Status::Ok();
  }
  return Status::Error("unsupported chunk compression '" + name + "'");
}

}  // namespace pushflow::mcap
