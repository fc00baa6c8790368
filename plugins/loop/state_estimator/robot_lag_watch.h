#pragma once
// How much older the robot state is than each object measurement (its "lag"), to tell two streams whose clocks
// disagree from a late robot sample or a short gap. Free of SDK types; the node feeds it one lag per measurement and
// turns its verdicts into a warning and a stop.
//
// A lag above max_lag_s makes the state not ready. One such measurement, or a short run of them (a robot sample
// late, the robot stream pausing), is harmless: the next fresh sample ends the run. A stretch in which every
// measurement lags too much means that no state is ever ready: the controller plans nothing and the robot stands
// still. With a steady lag while robot samples keep arriving, that is a constant offset between the two streams'
// clocks (a motion-capture clock 0.15 s late); with no new robot sample in the stretch it is a robot stream that
// has stopped. Either way the verdict is kWarn once, after warn_after_s of it, then kStop once after timeout_s.
//
// Stamps from two clocks cannot be told apart from a stream delivered late, so the watch measures the offset but
// never corrects it (see README.md, "Clock offsets").

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace pushflow::estimator {

struct RobotLagWatchOptions {
  double max_lag_s = 0.05;    // a larger lag makes the state not ready (the node's max_robot_age_s)
  double warn_after_s = 1.0;  // graph time of lagging measurements before the warning (once per run)
  double timeout_s = 2.0;     // graph time of lagging measurements before the stop; 0: never stop
  int64_t min_measurements = 5;  // a stretch needs this many lagging measurements before a warning or stop
};

enum class LagVerdict { kFine, kWarn, kStop };

class RobotLagWatch {
 public:
  // The lags the median of a stretch is taken over (the most recent ones).
  static constexpr size_t kRecentLags = 25;

  explicit RobotLagWatch(const RobotLagWatchOptions& options) : options_(options) {}

  // One measurement at stamp_ns, paired with the robot sample stamped robot_stamp_ns (its lag: stamp_ns minus that).
  // kWarn and kStop come at most once each per run.
  LagVerdict add(int64_t stamp_ns, int64_t robot_stamp_ns);

  // The current stretch of lagging measurements: how long (s, first to last stamp), how many, the median lag of its
  // last kRecentLags, and whether a new robot sample arrived in it. All 0 / false when the last measurement was fine.
  double stretch_s() const;
  int64_t stretch_count() const { return stretch_count_; }
  double stretch_median_lag_s() const;
  size_t stretch_median_of() const { return recent_.size(); }
  bool robot_advanced_in_stretch() const { return stretch_count_ > 0 && last_robot_ns_ != stretch_robot_ns_; }

  // The median lag of the whole run (of an evenly thinned sample beyond kRunSample lags); none before any.
  std::optional<double> run_median_lag_s() const;

 private:
  static constexpr size_t kRunSample = 4096;

  RobotLagWatchOptions options_;
  int64_t stretch_start_ns_ = 0, stretch_last_ns_ = 0, stretch_count_ = 0;
  int64_t stretch_robot_ns_ = 0, last_robot_ns_ = 0;  // the robot sample at the stretch's start, and the latest
  std::deque<double> recent_;                         // the stretch's last lags, s
  bool warned_ = false, stopped_ = false;
  // Every stride-th lag of the run; when full, every other one is dropped and the stride doubles.
  std::vector<double> run_lags_;
  int64_t run_stride_ = 1, run_seen_ = 0;
};

}  // namespace pushflow::estimator
