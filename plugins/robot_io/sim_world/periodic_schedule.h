#pragma once
// Tick times of a fixed-rate stream on the graph clock: round(k * 1e9 / rate_hz) ns for k = 0, 1, 2, ... Rounding
// each time from k (rather than adding a rounded period) keeps the stream from drifting.

#include <cmath>
#include <cstdint>
#include <limits>

namespace pushflow::sim_world {

class PeriodicSchedule {
 public:
  // rate_hz <= 0: a stream that never ticks.
  explicit PeriodicSchedule(double rate_hz) : rate_hz_(rate_hz) {}

  int64_t next_ns() const {
    return rate_hz_ > 0 ? std::llround(static_cast<double>(k_) * 1e9 / rate_hz_) : std::numeric_limits<int64_t>::max();
  }
  // True (and moves on) when a tick is due at or before t_ns.
  bool take_if_due(int64_t t_ns) {
    if (next_ns() > t_ns) return false;
    while (next_ns() <= t_ns) ++k_;
    return true;
  }

 private:
  double rate_hz_;
  int64_t k_ = 0;
};

}  // namespace pushflow::sim_world
