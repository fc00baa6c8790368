#include "surface_codes/code_book.h"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace pushflow::surface_codes {
namespace {

using pushflow::Status;
using pushflow::StatusBuilder;

constexpr char kMagic[8] = {'P', 'F', 'C', 'O', 'D', 'E', 'S', '1'};
constexpr int kMaxLevels = 24;
constexpr size_t kHeaderBytes = 32;
constexpr size_t kRecordBytes = 16;

// The host is little-endian, so values are copied byte for byte.
template <class T>
void put(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

template <class T>
T get(const char* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));
  return value;
}

}  // namespace

CodeBook CodeBook::from_assignment(int levels, const std::vector<Eigen::Vector3f>& points_m,
                                   const std::vector<uint32_t>& class_of_point, uint64_t sampling_seed) {
  CodeBook book;
  book.levels_ = levels;
  const size_t num_classes = size_t{1} << levels;
  std::vector<Eigen::Vector3d> sums(num_classes, Eigen::Vector3d::Zero());
  book.counts_.assign(num_classes, 0);
  for (size_t i = 0; i < points_m.size(); ++i) {
    sums[class_of_point[i]] += points_m[i].cast<double>();
    ++book.counts_[class_of_point[i]];
  }
  book.points_m_.assign(num_classes, Eigen::Vector3f::Zero());
  for (size_t c = 0; c < num_classes; ++c) {
    if (book.counts_[c] > 0) book.points_m_[c] = (sums[c] / book.counts_[c]).cast<float>();
  }
  book.num_source_points_ = points_m.size();
  book.sampling_seed_ = sampling_seed;
  return book;
}

uint32_t CodeBook::num_empty_classes() const {
  uint32_t empty = 0;
  for (uint32_t count : counts_) empty += count == 0;
  return empty;
}

CodeBook CodeBook::truncated(int levels) const {
  CodeBook coarse;
  coarse.levels_ = levels;
  coarse.num_source_points_ = num_source_points_;
  coarse.sampling_seed_ = sampling_seed_;
  const int drop = levels_ - levels;
  const size_t num_classes = size_t{1} << levels;
  std::vector<Eigen::Vector3d> sums(num_classes, Eigen::Vector3d::Zero());
  coarse.counts_.assign(num_classes, 0);
  for (size_t c = 0; c < counts_.size(); ++c) {
    sums[c >> drop] += points_m_[c].cast<double>() * counts_[c];
    coarse.counts_[c >> drop] += counts_[c];
  }
  coarse.points_m_.assign(num_classes, Eigen::Vector3f::Zero());
  for (size_t c = 0; c < num_classes; ++c) {
    if (coarse.counts_[c] > 0) coarse.points_m_[c] = (sums[c] / coarse.counts_[c]).cast<float>();
  }
  return coarse;
}

Status CodeBook::write(const std::string& path) const {
  PF_CHECK(levels_ >= 1 && levels_ <= kMaxLevels) << "code book for '" << path << "' has no classes";
  std::string bytes;
  bytes.reserve(kHeaderBytes + kRecordBytes * counts_.size());
  bytes.append(kMagic, sizeof(kMagic));
  put<uint32_t>(&bytes, static_cast<uint32_t>(levels_));
  put<uint32_t>(&bytes, 0);
  put<uint64_t>(&bytes, num_source_points_);
  put<uint64_t>(&bytes, sampling_seed_);
  for (size_t c = 0; c < counts_.size(); ++c) {
    const Eigen::Vector3f p = counts_[c] > 0 ? points_m_[c] : Eigen::Vector3f::Zero();
    put<float>(&bytes, p.x());
    put<float>(&bytes, p.y());
    put<float>(&bytes, p.z());
    put<uint32_t>(&bytes, counts_[c]);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  PF_CHECK(out.good()) << "code book '" << path << "': cannot open it for writing";
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  PF_CHECK(out.good()) << "code book '" << path << "': write failed";
  return Status::Ok();
}

Status CodeBook::read(const std::string& path, CodeBook* book) {
  std::error_code no_status;
  PF_CHECK(!std::filesystem::is_directory(path, no_status))
      << "code book '" << path << "': is a folder, not a file";
  std::ifstream in(path, std::ios::binary);
  PF_CHECK(in.good()) << "code book '" << path << "': cannot open it";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PF_CHECK(bytes.size() >= kHeaderBytes && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0)
      << "code book '" << path << "': not a surface code file (no PFCODES1 header)";
  const uint32_t levels = get<uint32_t>(bytes.data() + 8);
  PF_CHECK(levels >= 1 && levels <= kMaxLevels)
      << "code book '" << path << "': levels " << levels << " outside 1.." << kMaxLevels;
  const size_t num_classes = size_t{1} << levels;
  PF_CHECK(bytes.size() == kHeaderBytes + kRecordBytes * num_classes)
      << "code book '" << path << "': " << bytes.size() << " bytes, expected "
      << kHeaderBytes + kRecordBytes * num_classes << " for " << levels << " levels";

  CodeBook result;
  result.levels_ = static_cast<int>(levels);
  result.num_source_points_ = get<uint64_t>(bytes.data() + 16);
  result.sampling_seed_ = get<uint64_t>(bytes.data() + 24);
  result.points_m_.resize(num_classes);
  result.counts_.resize(num_classes);
  for (size_t c = 0; c < num_classes; ++c) {
    const char* record = bytes.data() + kHeaderBytes + kRecordBytes * c;
    result.points_m_[c] = Eigen::Vector3f(get<float>(record), get<float>(record + 4), get<float>(record + 8));
    result.counts_[c] = get<uint32_t>(record + 12);
    PF_CHECK(result.counts_[c] == 0 || result.points_m_[c].allFinite())
        << "code book '" << path << "': class " << c << " has a non-finite point";
  }
  *book = std::move(result);
  return Status::Ok();
}

}  // namespace pushflow::surface_codes
