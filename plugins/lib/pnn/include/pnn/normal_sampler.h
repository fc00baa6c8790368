#pragma once
// Fills float buffers with standard normal samples quickly: a xoshiro128+ stream turned into normals with the
// Box-Muller transform on whole arrays, so the log, sqrt, sin and cos vectorize. std::normal_distribution costs about
// 20 ns a sample, which is a sizeable part of an MPPI iteration.

#include <Eigen/Core>

#include <cstdint>

namespace pushflow::pnn {

class NormalSampler {
 public:
  explicit NormalSampler(uint64_t seed = 1);
  void reseed(uint64_t seed);
  // Overwrites every element of `out` with an independent N(0, 1) sample.
  void fill(Eigen::Ref<Eigen::MatrixXf> out);
  // A uniform integer in [0, n).
  uint32_t below(uint32_t n);

 private:
  uint32_t next();
  uint32_t s_[4];
  Eigen::ArrayXf u1_, u2_;
};

}  // namespace pushflow::pnn
