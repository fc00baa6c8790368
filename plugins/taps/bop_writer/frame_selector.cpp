#include "frame_selector.h"

#include <Eigen/Geometry>

#include <cmath>

namespace pushflow::bop {

const char* to_string(Manoeuvre manoeuvre) {
  switch (manoeuvre) {
    case Manoeuvre::kLeft: return "left";
    case Manoeuvre::kStraight: return "straight";
    case Manoeuvre::kRight: return "right";
  }
  return "?";
}

bool FrameSelector::moved_enough(const Eigen::Isometry3d& T_W_R) const {
  if (!has_reference_) return true;
  const Eigen::Isometry3d delta = last_T_W_R_.inverse() * T_W_R;
  const double moved_m = delta.translation().norm();
  const double turned_rad = Eigen::AngleAxisd(delta.rotation()).angle();
  return moved_m >= options_.min_motion_m || turned_rad >= options_.min_rotation_rad;
}

Manoeuvre FrameSelector::classify(double yaw_rate_rad_s) const {
  if (yaw_rate_rad_s > options_.turn_threshold_radps) return Manoeuvre::kLeft;
  if (yaw_rate_rad_s < -options_.turn_threshold_radps) return Manoeuvre::kRight;
  return Manoeuvre::kStraight;
}

std::optional<Split> FrameSelector::choose_split(Manoeuvre manoeuvre, double visib_fract) const {
  const int64_t k = counts_[static_cast<int>(manoeuvre)];
  const int64_t block = k / options_.split_block;
  const Split split = block % options_.test_every == options_.test_every - 1 ? Split::kTest : Split::kTrain;
  const double threshold = split == Split::kTrain ? options_.min_visib_fract_train : options_.min_visib_fract_test;
  if (visib_fract < threshold) return std::nullopt;
  return split;
}

void FrameSelector::record_written(const Eigen::Isometry3d& T_W_R, Manoeuvre manoeuvre) {
  ++counts_[static_cast<int>(manoeuvre)];
  last_T_W_R_ = T_W_R;
  has_reference_ = true;
}

}  // namespace pushflow::bop
