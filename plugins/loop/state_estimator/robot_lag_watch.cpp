#include "robot_lag_watch.h"

#include <algorithm>

namespace pushflow::estimator {
namespace {

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

}  // namespace

LagVerdict RobotLagWatch::add(int64_t stamp_ns, int64_t robot_stamp_ns) {
  const double lag_s = 1e-9 * static_cast<double>(stamp_ns - robot_stamp_ns);
  if (run_seen_++ % run_stride_ == 0) run_lags_.push_back(lag_s);
  if (run_lags_.size() == kRunSample) {
    for (size_t i = 0; i < kRunSample / 2; ++i) run_lags_[i] = run_lags_[2 * i];
    run_lags_.resize(kRunSample / 2);
    run_stride_ *= 2;
  }

  last_robot_ns_ = robot_stamp_ns;
  if (lag_s <= options_.max_lag_s) {  // a fresh sample ends any stretch: a late one or a gap was passing
    stretch_count_ = 0;
    recent_.clear();
    return LagVerdict::kFine;
  }
  if (stretch_count_++ == 0) {
    stretch_start_ns_ = stamp_ns;
    stretch_robot_ns_ = robot_stamp_ns;
  }
  stretch_last_ns_ = stamp_ns;
  recent_.push_back(lag_s);
  if (recent_.size() > kRecentLags) recent_.pop_front();

  if (stretch_count_ < options_.min_measurements) return LagVerdict::kFine;
  const double lasted_s = stretch_s();
  if (options_.timeout_s > 0 && lasted_s >= options_.timeout_s && !stopped_) {
    stopped_ = warned_ = true;
    return LagVerdict::kStop;
  }
  if (lasted_s >= options_.warn_after_s && !warned_) {
    warned_ = true;
    return LagVerdict::kWarn;
  }
  return LagVerdict::kFine;
}

double RobotLagWatch::stretch_s() const {
  return stretch_count_ > 0 ? 1e-9 * static_cast<double>(std::max<int64_t>(0, stretch_last_ns_ - stretch_start_ns_))
                            : 0.0;
}

double RobotLagWatch::stretch_median_lag_s() const {
  return recent_.empty() ? 0.0 : median_of(std::vector<double>(recent_.begin(), recent_.end()));
}

std::optional<double> RobotLagWatch::run_median_lag_s() const {
  if (run_lags_.empty()) return std::nullopt;
  return median_of(run_lags_);
}

}  // namespace pushflow::estimator
