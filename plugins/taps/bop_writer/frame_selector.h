#pragma once
// Decides which frames go into the dataset, and into which split.
//
// 1. Motion: a frame is a candidate only if the robot moved at least min_motion_m or turned at least
//    min_rotation_rad since the last written frame (near-duplicate images teach nothing). The first frame of a scene
//    is always a candidate.
// 2. Split: candidates are sorted into manoeuvres by the robot's yaw rate (left turn, straight, right turn), and
//    each manoeuvre counts its own written images. With counter k, image k goes to test when
//    (k / split_block) % test_every == test_every - 1, else to train: test_every = 5 gives 80/20 within every
//    manoeuvre, so left turns, right turns and straight pushes are spread equally over both splits. split_block > 1
//    keeps runs of consecutive (similar) images in one split. The assignment depends only on the order of frames,
//    so the same run gives the same split.
// 3. Visibility: a candidate whose visib_fract is below its split's threshold (min_visib_fract_train, default 0.2 as
//    in BOP training; min_visib_fract_test) is skipped, and its split's slot waits for the next candidate, which
//    keeps the split ratio exact.

#include "bop_dataset_writer.h"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>

namespace pushflow::bop {

struct FrameSelectorOptions {
  double min_motion_m = 0.02;
  double min_rotation_rad = 0.035;
  int test_every = 5;
  int split_block = 1;
  double min_visib_fract_train = 0.2;
  double min_visib_fract_test = 0.1;
  double turn_threshold_radps = 0.15;  // |yaw rate| above this is a turn
};

enum class Manoeuvre { kLeft = 0, kStraight = 1, kRight = 2 };
const char* to_string(Manoeuvre manoeuvre);

class FrameSelector {
 public:
  explicit FrameSelector(const FrameSelectorOptions& options) : options_(options) {}

  // Motion test against the last written frame's robot pose (T_W_R).
  bool moved_enough(const Eigen::Isometry3d& T_W_R) const;
  Manoeuvre classify(double yaw_rate_rad_s) const;
  // The split the next image of this manoeuvre goes to, or nullopt when its visibility is too low for that split.
  std::optional<Split> choose_split(Manoeuvre manoeuvre, double visib_fract) const;
  // Records a written frame: advances the manoeuvre's counter and moves the motion reference.
  void record_written(const Eigen::Isometry3d& T_W_R, Manoeuvre manoeuvre);
  // A new scene (episode) starts: its first frame is a candidate whatever the motion.
  void start_scene() { has_reference_ = false; }

  int64_t written(Manoeuvre manoeuvre) const { return counts_[static_cast<int>(manoeuvre)]; }

 private:
  FrameSelectorOptions options_;
  std::array<int64_t, 3> counts_{0, 0, 0};
  bool has_reference_ = false;
  Eigen::Isometry3d last_T_W_R_ = Eigen::Isometry3d::Identity();
};

}  // namespace pushflow::bop
