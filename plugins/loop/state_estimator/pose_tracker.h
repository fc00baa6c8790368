#pragma once
// The policy around a planar pose filter: time steps, outlier gating, restarts and the warm-up gate. Free of SDK
// types so it can be tested on its own; the node turns messages into calls of add_measurement().
//
// Per measurement (timestamp t, pose z):
//   1. z not finite                        -> kRejectedMalformed, nothing changes.
//   2. no track yet                        -> kStarted: the filter starts at z.
//   3. dt = t - t_last < 0                 -> kSkippedOutOfOrder; 0 <= dt < min_dt_s -> kSkippedTooClose. Both leave
//      the filter untouched (never predict backwards, never divide by ~0).
//   4. dt > max_gap_s                      -> kRestartedAfterGap: the track is too old to gate against.
//   5. predict to t; gate on the squared Mahalanobis distance of z against gate_chi2:
//        fails  -> kRejectedOutlier, the estimate is the prediction. A track that is not ready yet restarts at z at
//                  once (kRestartedDuringWarmup): a young track has a wide gate, and whichever of its first poses
//                  was wrong, keeping it would feed wrong velocities on. A ready track restarts only after
//                  max_consecutive_rejections failures in a row (kRestartedAfterRejections: the object really
//                  moved, or the track was wrong);
//        passes -> kAccepted, z is fused.
//   6. An estimate faster than max_speed_mps / max_omega_radps, or a numerical failure, restarts the track at z.
//
// Warm-up: ready() is false until warmup_count accepted estimates in a row were consistent: plausible speeds, and
// a velocity estimate that has settled. Settled means the standard deviations of (vx, vy) and of omega
//   - are at most settled_velocity_std_mps / settled_omega_std_radps, and
//   - have shrunk by at most settle_tolerance (relative) since the first estimate of the run: the covariance has
//     converged to the steady state that the noise model and the measurement rate give, whatever they are (an
//     absolute threshold alone would never be met by a noisy model, and be met too early at a high rate).
// The first measurement of a track gives no velocity, so ready() comes at the (warmup_count + 1)-th measurement at
// the earliest. A restart clears it; once ready, a lone outlier does not.

#include "filters/planar_pose_filter.h"

#include <cstdint>
#include <memory>

namespace pushflow::estimator {

struct PoseTrackerOptions {
  filters::FilterKind filter = filters::FilterKind::kConstantVelocityKf;
  filters::NoiseModel noise;
  double gate_chi2 = 16.27;  // chi-square, 3 degrees of freedom, p = 0.001
  int64_t max_consecutive_rejections = 5;
  int64_t warmup_count = 6;
  double settle_tolerance = 0.1;
  double settled_velocity_std_mps = 0.3;
  double settled_omega_std_radps = 0.6;
  double max_speed_mps = 2.0;
  double max_omega_radps = 4.0;
  double min_dt_s = 1e-4;
  double max_gap_s = 1.0;
};

enum class MeasurementOutcome {
  kStarted,
  kAccepted,
  kRejectedOutlier,
  kRestartedDuringWarmup,
  kRestartedAfterRejections,
  kRestartedAfterGap,
  kRestartedImplausible,  // implausible speed or numerical failure
  kSkippedOutOfOrder,
  kSkippedTooClose,
  kRejectedMalformed,
};
const char* to_string(MeasurementOutcome outcome);

// True when the outcome leaves an estimate at the measurement's time (everything but the skips and malformed).
bool has_estimate_at_measurement(MeasurementOutcome outcome);

struct TrackerCounters {
  int64_t accepted = 0;
  int64_t rejected_outliers = 0;
  int64_t restarts = 0;
  int64_t skipped = 0;
  int64_t malformed = 0;
};

class PoseTracker {
 public:
  explicit PoseTracker(const PoseTrackerOptions& options);

  // z = (x m, y m, theta rad) in W at stamp_ns.
  MeasurementOutcome add_measurement(int64_t stamp_ns, const Eigen::Vector3d& z);

  // Forgets the track (e.g. a new episode): the next measurement starts a new one, with a new warm-up.
  void reset();

  bool has_track() const { return has_track_; }
  bool ready() const { return ready_; }
  // The estimate at the last measurement time that produced one. Meaningful only when has_track().
  filters::PlanarMotion estimate() const { return filter_->estimate(); }
  int64_t last_stamp_ns() const { return last_stamp_ns_; }
  // Squared Mahalanobis distance of the last gated measurement (0 before any).
  double last_gate_distance() const { return last_gate_distance_; }
  const TrackerCounters& counters() const { return counters_; }
  const PoseTrackerOptions& options() const { return options_; }

 private:
  MeasurementOutcome restart(int64_t stamp_ns, const Eigen::Vector3d& z, MeasurementOutcome why);
  // Counts an accepted estimate towards the warm-up (or starts a new run of consistent estimates with it).
  void count_towards_warmup(const filters::PlanarMotion& m);
  bool is_plausible(const filters::PlanarMotion& m) const;

  PoseTrackerOptions options_;
  std::unique_ptr<filters::PlanarPoseFilter> filter_;
  bool has_track_ = false;
  bool ready_ = false;
  int64_t last_stamp_ns_ = 0;
  int64_t consistent_in_a_row_ = 0;
  int64_t rejections_in_a_row_ = 0;
  double last_gate_distance_ = 0.0;
  // Velocity standard deviations (linear, angular) at the first estimate of the current consistent run.
  double run_start_velocity_std_mps_ = 0.0;
  double run_start_omega_std_radps_ = 0.0;
  TrackerCounters counters_;
};

}  // namespace pushflow::estimator
