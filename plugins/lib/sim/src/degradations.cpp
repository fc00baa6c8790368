#include <sim/degradations.h>

#include <pushflow/planar_pose.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace pushflow::sim {

// Messages name the sim_world parameters that set the fields.
Status ImageDegradationConfig::validate() const {
  PF_CHECK(std::isfinite(noise_sigma_min) && std::isfinite(noise_sigma_max) && noise_sigma_min >= 0 &&
           noise_sigma_max >= noise_sigma_min && noise_sigma_max <= 100)
      << "image_noise_sigma must be a range with 0 <= min <= max <= 100 grey levels, got [" << noise_sigma_min << ", "
      << noise_sigma_max << "]";
  PF_CHECK(std::isfinite(motion_blur_exposure_s) && motion_blur_exposure_s >= 0 && motion_blur_exposure_s <= 0.1)
      << "motion_blur_exposure_s must be in [0, 0.1] s, got " << motion_blur_exposure_s;
  PF_CHECK(std::isfinite(blur_sigma_min_px) && std::isfinite(blur_sigma_max_px) && blur_sigma_min_px >= 0 &&
           blur_sigma_max_px >= blur_sigma_min_px && blur_sigma_max_px <= 10)
      << "image_blur_sigma_px must be a range with 0 <= min <= max <= 10 px, got [" << blur_sigma_min_px << ", "
      << blur_sigma_max_px << "]";
  PF_CHECK(std::isfinite(exposure_gain_min) && std::isfinite(exposure_gain_max) && exposure_gain_min > 0 &&
           exposure_gain_max >= exposure_gain_min && exposure_gain_max <= 4)
      << "exposure_gain must be a range with 0 < min <= max <= 4, got [" << exposure_gain_min << ", "
      << exposure_gain_max << "]";
  return Status::Ok();
}

ImageDegrader::ImageDegrader(const ImageDegradationConfig& config, uint64_t seed)
    : config_(config), random_(seed), noise_(random_.next_u64()) {}

void ImageDegrader::apply(cv::Mat* rgb, double yaw_rate_radps, double fx_px) {
  const double streak_px = fx_px * std::abs(yaw_rate_radps) * config_.motion_blur_exposure_s;
  if (streak_px >= 1.5) {
    const int length = static_cast<int>(std::lround(streak_px)) | 1;  // odd, so the streak is centred
    cv::blur(*rgb, *rgb, cv::Size(length, 1));
  }
  // Ranges of zero width draw nothing, so fixed settings give the same stream as before ranges existed.
  const double blur_sigma_px = random_.uniform(config_.blur_sigma_min_px, config_.blur_sigma_max_px);
  if (blur_sigma_px > 0) cv::GaussianBlur(*rgb, *rgb, cv::Size(0, 0), blur_sigma_px);
  const double gain = random_.uniform(config_.exposure_gain_min, config_.exposure_gain_max);
  if (gain != 1.0) rgb->convertTo(*rgb, CV_8UC3, gain);
  const double noise_sigma = random_.uniform(config_.noise_sigma_min, config_.noise_sigma_max);
  if (noise_sigma > 0) {
    cv::Mat noise(rgb->size(), CV_16SC3);
    noise_.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
    cv::Mat wide;
    rgb->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*rgb, CV_8UC3);  // saturates to [0, 255]
  }
}

Status PoseNoiseConfig::validate() const {
  PF_CHECK(std::isfinite(position_sigma_m) && position_sigma_m >= 0 && position_sigma_m <= 1)
      << "pose position noise sigma must be in [0, 1] m, got " << position_sigma_m;
  PF_CHECK(std::isfinite(yaw_sigma_rad) && yaw_sigma_rad >= 0 && yaw_sigma_rad <= 1)
      << "pose yaw noise sigma must be in [0, 1] rad, got " << yaw_sigma_rad;
  return Status::Ok();
}

void PoseNoise::apply(RobotPlanarState* s) {
  s->x += config_.position_sigma_m * random_.normal();
  s->y += config_.position_sigma_m * random_.normal();
  s->theta = wrap_angle(s->theta + config_.yaw_sigma_rad * random_.normal());
}

void PoseNoise::apply(ObjectPlanarState* s) {
  s->x += config_.position_sigma_m * random_.normal();
  s->y += config_.position_sigma_m * random_.normal();
  s->theta = wrap_angle(s->theta + config_.yaw_sigma_rad * random_.normal());
}

Eigen::Isometry3d with_planar_pose(const Eigen::Isometry3d& reference, double x, double y, double yaw) {
  const Eigen::Matrix3d R = reference.linear();
  const double true_yaw = yaw_of(R);
  Eigen::Isometry3d T = reference;
  T.linear() = Eigen::AngleAxisd(yaw - true_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  T.translation().x() = x;
  T.translation().y() = y;
  return T;
}

}  // namespace pushflow::sim
