#include "track_state_machine.h"

#include <algorithm>
#include <cmath>

namespace pushflow::track {
namespace {

double seconds_between(int64_t from_ns, int64_t to_ns) { return 1e-9 * static_cast<double>(to_ns - from_ns); }

// A check's margin as a fraction of its bound, clamped to [0, 1]: value / bound when larger is better.
double at_least(double value, double bound) { return bound <= 0.0 ? 1.0 : std::clamp(value / bound, 0.0, 1.0); }
// ... bound / value when smaller is better.
double at_most(double value, double bound) { return value <= bound ? 1.0 : std::clamp(bound / value, 0.0, 1.0); }

}  // namespace

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::kSearching: return "searching";
    case TrackState::kTracking: return "tracking";
    case TrackState::kLost: return "lost";
  }
  return "?";
}

Eigen::Vector2d innovation(const Eigen::Vector3d& pose, const Eigen::Vector3d& reference) {
  const double yaw = std::remainder(pose.z() - reference.z(), 2.0 * M_PI);
  return Eigen::Vector2d((pose.head<2>() - reference.head<2>()).norm(), std::abs(yaw));
}

double confidence(const FrameEvidence& frame, const TrackOptions& options) {
  if (!frame.has_pose || frame.correspondences <= 0 || !frame.pose.allFinite()) return 0.0;
  const double ratio = static_cast<double>(frame.inliers) / frame.correspondences;
  double c = std::min({at_least(frame.inliers, options.min_inliers), at_least(ratio, options.min_inlier_ratio),
                       at_least(frame.mask_iou, options.min_mask_iou)});
  if (frame.prediction) {
    const Eigen::Vector2d d = innovation(frame.pose, *frame.prediction);
    c = std::min({c, at_most(d(0), options.max_innovation_m), at_most(d(1), options.max_innovation_rad)});
  }
  return c;
}

void TrackStateMachine::enter(TrackState state, int64_t stamp_ns) {
  if (state == TrackState::kLost) {
    lost_since_ns_ = stamp_ns;
    ++stats_.losses;
  }
  if (state != TrackState::kTracking) last_passed_.reset();
  candidate_.reset();
  candidate_frames_ = 0;
  state_ = state;
}

void TrackStateMachine::reset() {
  enter(TrackState::kSearching, 0);
  first_frame_ns_.reset();
  previous_frame_ns_.reset();
  last_confident_ns_.reset();
  lost_since_ns_.reset();
}

TrackStep TrackStateMachine::update(int64_t stamp_ns, const FrameEvidence& frame) {
  if (previous_frame_ns_) stats_.seconds[static_cast<int>(state_)] += seconds_between(*previous_frame_ns_, stamp_ns);
  previous_frame_ns_ = stamp_ns;
  if (!first_frame_ns_) first_frame_ns_ = stamp_ns;

  // While tracking, the pose is checked against the prediction (or the track's last pose); while searching or
  // lost, against nothing: a box found anywhere may start a track.
  const auto checked_confidence = [&] {
    FrameEvidence checked = frame;
    checked.prediction.reset();
    if (state_ == TrackState::kTracking) checked.prediction = frame.prediction ? frame.prediction : last_passed_;
    return confidence(checked, options_);
  };
  TrackStep step;
  step.confidence = checked_confidence();

  // The time rules. A track is lost at a frame that is not confident when its last confident frame is more than
  // lose_after_s old. A frame after a camera gap that is confident, where the track has the box, keeps it: missing
  // frames are no evidence that the box is gone.
  if (state_ == TrackState::kTracking && seconds_between(*last_confident_ns_, stamp_ns) > options_.lose_after_s) {
    if (step.confidence < 1.0) {
      enter(TrackState::kLost, stamp_ns);
      step.confidence = checked_confidence();
    } else {
      ++stats_.gaps_bridged;
    }
  }
  if (state_ == TrackState::kLost && seconds_between(*lost_since_ns_, stamp_ns) > options_.search_after_s) {
    enter(TrackState::kSearching, stamp_ns);
  }
  const bool confident = step.confidence >= 1.0;

  if (state_ == TrackState::kTracking) {
    if (confident) {
      step.pass_pose = true;
      last_confident_ns_ = stamp_ns;
      last_passed_ = frame.pose;
    }
  } else if (!confident) {
    candidate_.reset();
    candidate_frames_ = 0;
  } else {
    FrameEvidence against_candidate = frame;  // the acquisition's previous pose as the prediction
    against_candidate.prediction = candidate_;
    const bool consistent = candidate_ && confidence(against_candidate, options_) >= 1.0;
    candidate_frames_ = consistent ? candidate_frames_ + 1 : 1;
    candidate_ = frame.pose;
    if (candidate_frames_ >= options_.acquire_frames) {
      if (state_ == TrackState::kLost) stats_.reacquisition_s.push_back(seconds_between(*lost_since_ns_, stamp_ns));
      if (!stats_.first_acquisition_s) stats_.first_acquisition_s = seconds_between(*first_frame_ns_, stamp_ns);
      ++stats_.acquisitions;
      enter(TrackState::kTracking, stamp_ns);
      step.pass_pose = step.new_track = true;
      last_confident_ns_ = stamp_ns;
      last_passed_ = frame.pose;
    }
  }

  ++stats_.frames[static_cast<int>(state_)];
  stats_.confidence_sum += step.confidence;
  step.state = state_;
  return step;
}

}  // namespace pushflow::track
