#pragma once
// A small random generator with a fixed algorithm (SplitMix64), so a seed gives the same draws with every compiler
// and standard library (std::uniform_real_distribution does not promise that).

#include <cmath>
#include <cstdint>

namespace pushflow::sim {

class SeededRandom {
 public:
  explicit SeededRandom(uint64_t seed) : state_(seed) {}

  uint64_t next_u64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi]; lo when the range is empty.
  double uniform(double lo, double hi) { return hi > lo ? lo + (hi - lo) * uniform01() : lo; }
  // Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform01(), u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  uint64_t state_;
};

// Mixes two numbers into one seed (e.g. a graph seed and a trial index).
inline uint64_t mix_seed(uint64_t a, uint64_t b) {
  SeededRandom r(a ^ (b * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
  return r.next_u64();
}

}  // namespace pushflow::sim
