#pragma once
// The class -> 3D point dictionary of the surface codes: for each of the 2^levels classes, the mean of the surface
// points in that class (object frame, metres), or nothing when the class is empty. Empty classes are never mapped to
// a point (a decoder skips them).
//
// File format (".pfcodes", little-endian binary, 32-byte header then one 16-byte record per class):
//   offset  size  field
//   0       8     magic "PFCODES1"
//   8       4     uint32 levels L (1..24)
//   12      4     uint32 reserved, 0
//   16      8     uint64 number of surface points the codes were built from
//   24      8     uint64 seed of the surface sampling
//   32      16*2^L  records, class 0 first: float32 x, y, z (metres, object frame O), uint32 point count
//                  (count 0 = empty class; its x, y, z are written as 0 and must be ignored)

#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::surface_codes {

class CodeBook {
 public:
  CodeBook() = default;

  // Builds the dictionary from every point's class (from assign_surface_codes).
  static CodeBook from_assignment(int levels, const std::vector<Eigen::Vector3f>& points_m,
                                  const std::vector<uint32_t>& class_of_point, uint64_t sampling_seed);

  // Reads and writes the file format above. Errors name the file and what is wrong with it.
  static pushflow::Status read(const std::string& path, CodeBook* book);
  pushflow::Status write(const std::string& path) const;

  int levels() const { return levels_; }
  uint32_t num_classes() const { return static_cast<uint32_t>(counts_.size()); }
  bool has_point(uint32_t class_id) const { return class_id < counts_.size() && counts_[class_id] > 0; }
  // Precondition: has_point(class_id).
  const Eigen::Vector3f& point_m(uint32_t class_id) const { return points_m_[class_id]; }
  uint32_t point_count(uint32_t class_id) const { return counts_[class_id]; }
  uint32_t num_empty_classes() const;
  uint64_t num_source_points() const { return num_source_points_; }
  uint64_t sampling_seed() const { return sampling_seed_; }

  // The same codes cut to their first `levels` bits (a coarser code map): class c of the result is the union of the
  // classes c << (L - levels) ... ((c + 1) << (L - levels)) - 1, its point their count-weighted mean.
  // Precondition: 1 <= levels <= this->levels().
  CodeBook truncated(int levels) const;

 private:
  int levels_ = 0;
  std::vector<Eigen::Vector3f> points_m_;
  std::vector<uint32_t> counts_;
  uint64_t num_source_points_ = 0;
  uint64_t sampling_seed_ = 0;
};

}  // namespace pushflow::surface_codes
