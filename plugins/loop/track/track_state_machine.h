#pragma once
// The track state machine of a camera loop that can lose its box and find it again:
//
//   SEARCHING --acquire_frames confident, consistent frames--> TRACKING
//   TRACKING  --a frame not confident, none for lose_after_s-> LOST
//   LOST      --acquire_frames confident, consistent frames--> TRACKING (a new track: the filter starts again)
//   LOST      --not re-acquired within search_after_s-------> SEARCHING (the old prediction is forgotten)
//
// Each camera frame brings its evidence (FrameEvidence): the PnP inlier count and ratio, the agreement of the CNN's
// object mask with the silhouette of the pose found, and the innovation of that pose against the loop's prediction.
// A frame is confident when every check passes (confidence() == 1). While tracking, confident poses pass on to the
// filter; other frames pass nothing. While searching or lost, a track starts after acquire_frames confident frames
// in a row whose poses agree with each other (within the innovation bounds), so one lucky frame starts none.
//
// Time rules are applied at each frame, so a camera that goes dark leaves the track TRACKING until the first frame
// after the gap. That frame keeps the track when it is confident where the track has the box (missing frames are no
// evidence that the box is gone: the gap is bridged), and else finds it LOST. The machine keeps its own statistics:
// time and frames per state, losses, bridged gaps, acquisitions and re-acquisition times (LOST declared -> TRACKING
// again).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace pushflow::track {

enum class TrackState { kSearching = 0, kTracking = 1, kLost = 2 };
inline constexpr int kNumTrackStates = 3;
const char* to_string(TrackState state);

struct TrackOptions {
  int min_inliers = 30;             // PnP inliers a confident frame has at least
  double min_inlier_ratio = 0.1;    // ... and inliers over correspondences
  double min_mask_iou = 0.4;        // ... and IoU of the CNN's object mask with the pose's silhouette
  double max_innovation_m = 0.15;   // ... and a position this near the prediction (plane), m
  double max_innovation_rad = 0.35; // ... and a yaw this near it, rad
  int acquire_frames = 2;           // confident, mutually consistent frames in a row that start a track
  double lose_after_s = 0.3;        // no confident frame for this long: lost at the next frame that is not confident, s
  double search_after_s = 1.0;      // a lost track not re-acquired for this long goes back to searching, s
};

// One frame's evidence. Without a pose the frame is not confident; the innovation is absent when there is nothing
// to compare with (no prediction).
struct FrameEvidence {
  bool has_pose = false;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // the frame's box pose in the plane: x, y (m), yaw (rad)
  int inliers = 0;
  int correspondences = 0;
  double mask_iou = 0.0;
  std::optional<Eigen::Vector3d> prediction;  // the loop's prediction for the frame (x, y, yaw), when it has one
};

// In [0, 1]: the weakest of the checks as a fraction of its bound (inliers / min_inliers, ...; for the innovation,
// bound / innovation), so 1 means every check passes and the frame is confident.
double confidence(const FrameEvidence& frame, const TrackOptions& options);

// The planar innovation of `pose` against `reference`: distance (m) and |yaw difference| wrapped to [0, pi] (rad).
Eigen::Vector2d innovation(const Eigen::Vector3d& pose, const Eigen::Vector3d& reference);

struct TrackStep {
  TrackState state = TrackState::kSearching;  // after this frame
  double confidence = 0.0;
  bool pass_pose = false;  // the frame's pose goes on to the filter
  bool new_track = false;  // ... and it is the first of a new track
};

struct TrackStats {
  int64_t frames[kNumTrackStates] = {};
  double seconds[kNumTrackStates] = {};  // frame-to-frame time, counted in the state it was spent in
  int64_t acquisitions = 0;              // tracks started (the first one included)
  int64_t losses = 0;
  int64_t gaps_bridged = 0;  // confident frames that kept the track after more than lose_after_s without one
  std::optional<double> first_acquisition_s;  // from the first frame
  std::vector<double> reacquisition_s;        // LOST declared -> TRACKING, one per re-acquisition
  double confidence_sum = 0.0;
};

class TrackStateMachine {
 public:
  explicit TrackStateMachine(const TrackOptions& options) : options_(options) {}

  // The frame at stamp_ns (stamps increase). In TRACKING the innovation is taken against frame.prediction, or,
  // while the track has none newer than its start (the caller says so by leaving it empty), against the last pose
  // passed.
  TrackStep update(int64_t stamp_ns, const FrameEvidence& frame);

  // Back to SEARCHING, as at the start of a trial; the statistics are kept.
  void reset();

  TrackState state() const { return state_; }
  const TrackStats& stats() const { return stats_; }
  const TrackOptions& options() const { return options_; }

 private:
  void enter(TrackState state, int64_t stamp_ns);

  TrackOptions options_;
  TrackState state_ = TrackState::kSearching;
  std::optional<int64_t> first_frame_ns_, previous_frame_ns_, last_confident_ns_, lost_since_ns_;
  std::optional<Eigen::Vector3d> last_passed_;  // the last pose passed in the current track
  std::optional<Eigen::Vector3d> candidate_;    // the last pose of an acquisition in progress
  int candidate_frames_ = 0;
  TrackStats stats_;
};

}  // namespace pushflow::track
