#pragma once
// A small, fast, seedable generator for RANSAC sampling (xoshiro128+ style state, splitmix64 seeding). Not for
// statistics that need high-quality randomness; plenty for drawing sample indices.

#include <cstdint>

namespace pushflow::pnp_solver {

class FastRng {
 public:
  explicit FastRng(uint64_t seed) {
    for (uint32_t& word : state_) word = static_cast<uint32_t>(splitmix64(&seed));
  }

  uint32_t next() {
    const uint32_t result = state_[0] + state_[3];
    const uint32_t t = state_[1] << 9;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = (state_[3] << 11) | (state_[3] >> 21);
    return result;
  }

  // Uniform in [0, n) by multiply-shift (the bias is below 2^-32 * n, irrelevant here).
  uint32_t below(uint32_t n) { return static_cast<uint32_t>((static_cast<uint64_t>(next()) * n) >> 32); }

 private:
  static uint64_t splitmix64(uint64_t* x) {
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  uint32_t state_[4];
};

}  // namespace pushflow::pnp_solver
