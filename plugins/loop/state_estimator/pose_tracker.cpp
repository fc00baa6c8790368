#include "pose_tracker.h"

#include <algorithm>
#include <cmath>

namespace pushflow::estimator {

const char* to_string(MeasurementOutcome outcome) {
  switch (outcome) {
    case MeasurementOutcome::kStarted: return "started";
    case MeasurementOutcome::kAccepted: return "accepted";
    case MeasurementOutcome::kRejectedOutlier: return "rejected as outlier";
    case MeasurementOutcome::kRestartedDuringWarmup: return "restarted (outlier during warm-up)";
    case MeasurementOutcome::kRestartedAfterRejections: return "restarted after consecutive rejections";
    case MeasurementOutcome::kRestartedAfterGap: return "restarted after a gap";
    case MeasurementOutcome::kRestartedImplausible: return "restarted after an implausible estimate";
    case MeasurementOutcome::kSkippedOutOfOrder: return "skipped (older than the last measurement)";
    case MeasurementOutcome::kSkippedTooClose: return "skipped (too close to the last measurement)";
    case MeasurementOutcome::kRejectedMalformed: return "rejected as malformed";
  }
  return "unknown";
}

bool has_estimate_at_measurement(MeasurementOutcome outcome) {
  return outcome != MeasurementOutcome::kSkippedOutOfOrder && outcome != MeasurementOutcome::kSkippedTooClose &&
         outcome != MeasurementOutcome::kRejectedMalformed;
}

PoseTracker::PoseTracker(const PoseTrackerOptions& options)
    : options_(options), filter_(filters::make_filter(options.filter, options.noise)) {}

MeasurementOutcome PoseTracker::add_measurement(int64_t stamp_ns, const Eigen::Vector3d& z) {
  if (!z.allFinite()) {
    ++counters_.malformed;
    return MeasurementOutcome::kRejectedMalformed;
  }
  if (!has_track_) return restart(stamp_ns, z, MeasurementOutcome::kStarted);

  const double dt_s = 1e-9 * static_cast<double>(stamp_ns - last_stamp_ns_);
  if (dt_s < 0.0) {
    ++counters_.skipped;
    return MeasurementOutcome::kSkippedOutOfOrder;
  }
  if (dt_s < options_.min_dt_s) {
    ++counters_.skipped;
    return MeasurementOutcome::kSkippedTooClose;
  }
  if (dt_s > options_.max_gap_s) return restart(stamp_ns, z, MeasurementOutcome::kRestartedAfterGap);

  if (!filter_->predict(dt_s)) return restart(stamp_ns, z, MeasurementOutcome::kRestartedImplausible);
  last_stamp_ns_ = stamp_ns;

  last_gate_distance_ = filter_->innovation(z).normalized_squared();
  if (!(last_gate_distance_ <= options_.gate_chi2)) {  // also catches NaN
    ++counters_.rejected_outliers;
    if (!ready_) return restart(stamp_ns, z, MeasurementOutcome::kRestartedDuringWarmup);
    if (++rejections_in_a_row_ >= options_.max_consecutive_rejections) {
      return restart(stamp_ns, z, MeasurementOutcome::kRestartedAfterRejections);
    }
    return MeasurementOutcome::kRejectedOutlier;
  }
  rejections_in_a_row_ = 0;

  if (!filter_->update(z)) return restart(stamp_ns, z, MeasurementOutcome::kRestartedImplausible);
  const filters::PlanarMotion m = filter_->estimate();
  if (!is_plausible(m)) return restart(stamp_ns, z, MeasurementOutcome::kRestartedImplausible);
  ++counters_.accepted;

  count_towards_warmup(m);
  return MeasurementOutcome::kAccepted;
}

void PoseTracker::reset() {
  if (has_track_) ++counters_.restarts;
  has_track_ = false;
  ready_ = false;
}

MeasurementOutcome PoseTracker::restart(int64_t stamp_ns, const Eigen::Vector3d& z, MeasurementOutcome why) {
  if (has_track_) ++counters_.restarts;
  filter_->initialize(z);
  has_track_ = true;
  last_stamp_ns_ = stamp_ns;
  consistent_in_a_row_ = 0;
  rejections_in_a_row_ = 0;
  last_gate_distance_ = 0.0;
  // A fresh track has only the prior's velocities: ready at once only when no warm-up is asked for.
  ready_ = options_.warmup_count == 0;
  return why;
}

bool PoseTracker::is_plausible(const filters::PlanarMotion& m) const {
  if (!m.pose.allFinite() || !m.velocity.allFinite()) return false;
  return m.velocity.head<2>().norm() <= options_.max_speed_mps && std::abs(m.velocity(2)) <= options_.max_omega_radps;
}

void PoseTracker::count_towards_warmup(const filters::PlanarMotion& m) {
  const double linear_std = std::sqrt(std::max(m.velocity_covariance(0, 0), m.velocity_covariance(1, 1)));
  const double angular_std = std::sqrt(m.velocity_covariance(2, 2));
  if (linear_std > options_.settled_velocity_std_mps || angular_std > options_.settled_omega_std_radps) {
    consistent_in_a_row_ = 0;
    return;
  }
  const double keep = 1.0 - options_.settle_tolerance;
  const bool still_settled = consistent_in_a_row_ > 0 && linear_std >= keep * run_start_velocity_std_mps_ &&
                             angular_std >= keep * run_start_omega_std_radps_;
  if (still_settled) {
    ++consistent_in_a_row_;
  } else {  // the spread is still shrinking: a new run starts here
    consistent_in_a_row_ = 1;
    run_start_velocity_std_mps_ = linear_std;
    run_start_omega_std_radps_ = angular_std;
  }
  if (consistent_in_a_row_ >= options_.warmup_count) ready_ = true;
}

}  // namespace pushflow::estimator
