#pragma once
// Optional, seeded imperfections for the simulated sensors: camera noise, motion blur, defocus blur and exposure
// changes for the images; Gaussian noise for the motion-capture pose streams. All are off by default (zero settings).

#include <sim/push_world.h>
#include <sim/seeded_random.h>
#include <pushflow/status.h>

#include <opencv2/core.hpp>

#include <cstdint>

namespace pushflow::sim {

struct ImageDegradationConfig {
  // Additive Gaussian pixel noise, in 8-bit grey levels; its sigma is drawn per frame in [min, max].
  double noise_sigma_min = 0.0;
  double noise_sigma_max = 0.0;
  double motion_blur_exposure_s = 0.0;  // shutter time: the horizontal blur streak is fx * |w| * exposure pixels
  // Gaussian blur (defocus), sigma in pixels drawn per frame in [min, max]; 0 = none.
  double blur_sigma_min_px = 0.0;
  double blur_sigma_max_px = 0.0;
  double exposure_gain_min = 1.0;    // per-frame brightness gain, drawn uniformly in [min, max]
  double exposure_gain_max = 1.0;
  Status validate() const;
  bool enabled() const {
    return noise_sigma_max > 0 || motion_blur_exposure_s > 0 || blur_sigma_max_px > 0 || exposure_gain_min != 1.0 ||
           exposure_gain_max != 1.0;
  }
};

class ImageDegrader {
 public:
  ImageDegrader(const ImageDegradationConfig& config, uint64_t seed);
  // Degrades a CV_8UC3 image in place: motion blur, defocus blur, exposure gain, then noise (the order of a camera).
  // `yaw_rate_radps` and `fx_px` size the rotational motion blur.
  void apply(cv::Mat* rgb, double yaw_rate_radps, double fx_px);

 private:
  ImageDegradationConfig config_;
  SeededRandom random_;
  cv::RNG noise_;  // OpenCV's fixed-algorithm generator, seeded from random_
};

struct PoseNoiseConfig {
  double position_sigma_m = 0.0;  // per axis, x and y
  double yaw_sigma_rad = 0.0;
  Status validate() const;
  bool enabled() const { return position_sigma_m > 0 || yaw_sigma_rad > 0; }
};

// Adds independent Gaussian noise to planar poses (velocities are left as simulated).
class PoseNoise {
 public:
  PoseNoise(const PoseNoiseConfig& config, uint64_t seed) : config_(config), random_(seed) {}
  void apply(RobotPlanarState* state);
  void apply(ObjectPlanarState* state);

 private:
  PoseNoiseConfig config_;
  SeededRandom random_;
};

// A planar pose (x, y, yaw) lifted back into 3D with the height and tilt of `reference` (e.g. the true pose).
Eigen::Isometry3d with_planar_pose(const Eigen::Isometry3d& reference, double x, double y, double yaw);

}  // namespace pushflow::sim
