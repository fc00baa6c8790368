#include "pnn/normal_sampler.h"

namespace pushflow::pnn {
namespace {

uint64_t splitmix64(uint64_t* x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline uint32_t rotl(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

}  // namespace

NormalSampler::NormalSampler(uint64_t seed) { reseed(seed); }

void NormalSampler::reseed(uint64_t seed) {
  uint64_t x = seed;
  const uint64_t a = splitmix64(&x), b = splitmix64(&x);
  s_[0] = static_cast<uint32_t>(a);
  s_[1] = static_cast<uint32_t>(a >> 32);
  s_[2] = static_cast<uint32_t>(b);
  s_[3] = static_cast<uint32_t>(b >> 32) | 1u;  // never all zero
}

uint32_t NormalSampler::next() {
  const uint32_t result = s_[0] + s_[3];
  const uint32_t t = s_[1] << 9;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 11);
  return result;
}

uint32_t NormalSampler::below(uint32_t n) {
  return static_cast<uint32_t>((static_cast<uint64_t>(next()) * n) >> 32);
}

void NormalSampler::fill(Eigen::Ref<Eigen::MatrixXf> out) {
  const Eigen::Index n = out.size();
  const Eigen::Index pairs = (n + 1) / 2;
  u1_.resize(pairs);
  u2_.resize(pairs);
  constexpr float kScale = 1.0f / 16777216.0f;  // 24 random bits -> [0, 1)
  for (Eigen::Index i = 0; i < pairs; ++i) {
    u1_(i) = (static_cast<float>(next() >> 8) + 1.0f) * kScale;  // (0, 1]: log stays finite
    u2_(i) = static_cast<float>(next() >> 8) * kScale;
  }
  const Eigen::ArrayXf radius = (-2.0f * u1_.log()).sqrt();
  const Eigen::ArrayXf angle = 6.28318530718f * u2_;
  const Eigen::ArrayXf a = radius * angle.cos();
  const Eigen::ArrayXf b = radius * angle.sin();
  // `out` may be a strided block; copy element by element in its own order.
  Eigen::Index k = 0;
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    for (Eigen::Index r = 0; r < out.rows(); ++r, ++k) out(r, c) = (k % 2 == 0) ? a(k / 2) : b(k / 2);
  }
}

}  // namespace pushflow::pnn
