#include "region_tracking/region_tracker.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace pushflow::region_tracking {
namespace {

constexpr int kMinLines = 6;  // fewer measured lines do not constrain six degrees of freedom

// d pixel / d point of the pinhole projection at X (camera frame).
Eigen::Matrix<double, 2, 3> projection_jacobian(const camera::PinholeCamera& camera, const Eigen::Vector3d& X) {
  const double iz = 1.0 / X.z();
  Eigen::Matrix<double, 2, 3> J;
  J << camera.fx * iz, 0, -camera.fx * X.x() * iz * iz, 0, camera.fy * iz, -camera.fy * X.y() * iz * iz;
  return J;
}

// The pixel nearest to `centre + offset * normal`; the caller has kept the line inside the image.
const cv::Vec3b& pixel_at(const cv::Mat& rgb, const Eigen::Vector2d& centre, const Eigen::Vector2d& normal,
                          double offset) {
  const Eigen::Vector2d p = centre + offset * normal;
  return rgb.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
}

// The twist (rotation, translation) applied on the left, in the camera frame.
void apply_twist(const Eigen::Matrix<double, 6, 1>& theta, Eigen::Isometry3d* T) {
  const Eigen::Vector3d w = theta.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d R =
      angle > 1e-12 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() = R * T->linear();
  moved.translation() = R * T->translation() + theta.tail<3>();
  *T = moved;
}

}  // namespace

Status RegionTrackerOptions::validate() const {
  if (scales.empty()) return Status::Error("scales is empty: at least one scale, e.g. 5,3,2,1");
  for (int s : scales) {
    if (s < 1 || s > 32) return Status::Error("scale " + std::to_string(s) + " is not 1 to 32 pixels per segment");
  }
  if (updates_per_scale < 1 || updates_per_scale > 20) return Status::Error("updates_per_scale must be 1 to 20");
  if (segments_per_side < 3 || segments_per_side > 64) return Status::Error("segments_per_side must be 3 to 64");
  if (histogram_bits < 1 || histogram_bits > 6) return Status::Error("histogram_bits must be 1 to 6");
  for (double rate : {learning_rate_foreground, learning_rate_background}) {
    if (!(rate >= 0 && rate <= 1)) return Status::Error("learning rates must be 0 to 1");
  }
  if (!(min_learning_confidence >= 0 && min_learning_confidence <= 1)) {
    return Status::Error("min_learning_confidence must be 0 to 1");
  }
  if (!(step_amplitude > 0 && step_amplitude < 0.5)) return Status::Error("step_amplitude must be in (0, 0.5)");
  if (!(step_slope > 0) || !std::isfinite(step_slope)) return Status::Error("step_slope must be positive");
  if (!(min_variance_segments > 0) || !std::isfinite(min_variance_segments)) {
    return Status::Error("min_variance_segments must be positive");
  }
  if (!(regularization_rotation >= 0) || !(regularization_translation >= 0) ||
      !std::isfinite(regularization_rotation) || !std::isfinite(regularization_translation)) {
    return Status::Error("regularization weights must be finite and not negative");
  }
  return Status::Ok();
}

RegionTracker::RegionTracker(std::shared_ptr<const ContourModel> model, RegionTrackerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  const size_t bins = size_t{1} << (3 * options_.histogram_bits);
  foreground_.assign(bins, 0.0f);
  background_.assign(bins, 0.0f);
  // h_f(x) at x = (segment - boundary) + 1/2 for every offset a line can have: segments -K..K-1, boundaries
  // -(K-1)..K-1, so (segment - boundary) is in [-2K+1, 2K-2]; the table is indexed by it plus 2K.
  const int K = options_.segments_per_side;
  step_table_.resize(4 * K);
  for (int i = 0; i < 4 * K; ++i) {
    const double x = (i - 2 * K) + 0.5;
    step_table_[i] = 0.5 - options_.step_amplitude * std::tanh(x / (2.0 * options_.step_slope));
  }
}

int RegionTracker::bin(const cv::Vec3b& rgb) const {
  const int shift = 8 - options_.histogram_bits;
  const int b = options_.histogram_bits;
  return ((rgb[0] >> shift) << (2 * b)) | ((rgb[1] >> shift) << b) | (rgb[2] >> shift);
}

double RegionTracker::foreground_probability(const cv::Vec3b& rgb) const {
  const int i = bin(rgb);
  const double f = foreground_[i], b = background_[i];
  if (f + b <= 0) return 0.5;
  return std::clamp(f / (f + b), 1e-3, 1.0 - 1e-3);
}

void RegionTracker::lay_lines(const camera::PinholeCamera& camera, const Eigen::Isometry3d& T_C_O, double reach_px) {
  lines_.clear();
  const ContourView& view = model_->nearest_view(T_C_O.inverse().translation());
  const double max_u = camera.width - 1.0, max_v = camera.height - 1.0;
  for (const ContourPoint& point : view.points) {
    Line line;
    line.X_C = T_C_O * point.p_O.cast<double>();
    if (line.X_C.z() < 1e-3) continue;
    line.centre = camera.project(line.X_C);
    const Eigen::Matrix<double, 2, 3> J = projection_jacobian(camera, line.X_C);
    const Eigen::Vector2d n = J * (T_C_O.linear() * point.n_O.cast<double>());
    if (n.norm() < 1e-9) continue;
    line.normal = n.normalized();
    line.along = line.normal.transpose() * J;
    const Eigen::Vector2d a = line.centre - reach_px * line.normal, b = line.centre + reach_px * line.normal;
    if (std::min(a.x(), b.x()) < 0 || std::min(a.y(), b.y()) < 0 || std::max(a.x(), b.x()) > max_u ||
        std::max(a.y(), b.y()) > max_v) {
      continue;
    }
    lines_.push_back(line);
  }
}

bool RegionTracker::update(const cv::Mat& rgb, const camera::PinholeCamera& camera, int scale,
                           Eigen::Isometry3d* T_C_O) {
  const int K = options_.segments_per_side;
  lay_lines(camera, *T_C_O, K * scale + 1.0);
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  std::vector<double> segment(2 * K), likelihood(2 * K - 1);
  int measured = 0;
  for (const Line& line : lines_) {
    // Each segment's object probability: its pixels' probabilities combined as independent evidence.
    for (int k = -K; k < K; ++k) {
      double object = 1, surroundings = 1;
      for (int j = 0; j < scale; ++j) {
        const double p = foreground_probability(pixel_at(rgb, line.centre, line.normal, k * scale + j + 0.5));
        object *= p;
        surroundings *= 1 - p;
      }
      segment[k + K] = object / (object + surroundings);
    }
    // The contour at boundary d (segments outward from the line's centre): every segment inside it is the object
    // and every one outside it the surroundings, each with the smoothed step's certainty.
    double total = 0;
    for (int d = -(K - 1); d <= K - 1; ++d) {
      double l = 1;
      for (int k = -K; k < K; ++k) {
        const double h = step_table_[k - d + 2 * K];
        const double p = segment[k + K];
        l *= h * p + (1 - h) * (1 - p);
      }
      likelihood[d + K - 1] = l;
      total += l;
    }
    if (!(total > 0) || !std::isfinite(total)) continue;
    double mean = 0;
    for (int d = -(K - 1); d <= K - 1; ++d) mean += d * likelihood[d + K - 1];
    mean /= total;
    double variance = 0;
    for (int d = -(K - 1); d <= K - 1; ++d) variance += (d - mean) * (d - mean) * likelihood[d + K - 1];
    variance = std::max(variance / total, options_.min_variance_segments);
    const double mean_px = mean * scale, weight = 1.0 / (variance * scale * scale);
    // d (contour displacement along the normal) / d twist: a = n^T dpi/dX (line.along), dX = w x X + v.
    Eigen::Matrix<double, 6, 1> J;
    J.head<3>() = line.X_C.cross(line.along.transpose());
    J.tail<3>() = line.along.transpose();
    H.noalias() += weight * J * J.transpose();
    g.noalias() += weight * mean_px * J;
    ++measured;
  }
  if (measured < kMinLines) return false;
  H.diagonal().head<3>().array() += options_.regularization_rotation;
  H.diagonal().tail<3>().array() += options_.regularization_translation;
  const Eigen::Matrix<double, 6, 1> theta = H.ldlt().solve(g);
  if (!theta.allFinite()) return false;
  apply_twist(theta, T_C_O);
  return true;
}

void RegionTracker::learn(const cv::Mat& rgb, double rate_foreground, double rate_background) {
  const int K = options_.segments_per_side;
  std::vector<float> object(foreground_.size(), 0.0f), surroundings(background_.size(), 0.0f);
  double n_object = 0, n_surroundings = 0;
  // Pixels a pixel or more from the contour on either side; the ones on it belong to neither.
  for (const Line& line : lines_) {
    for (int o = -K; o <= -2; ++o, ++n_object) object[bin(pixel_at(rgb, line.centre, line.normal, o + 0.5))] += 1;
    for (int o = 1; o < K; ++o, ++n_surroundings) {
      surroundings[bin(pixel_at(rgb, line.centre, line.normal, o + 0.5))] += 1;
    }
  }
  auto blend = [](std::vector<float>& histogram, const std::vector<float>& counts, double n, double rate) {
    if (n <= 0) return;
    for (size_t i = 0; i < histogram.size(); ++i) {
      histogram[i] = static_cast<float>((1 - rate) * histogram[i] + rate * counts[i] / n);
    }
  };
  blend(foreground_, object, n_object, rate_foreground);
  blend(background_, surroundings, n_surroundings, rate_background);
}

double RegionTracker::separation(const cv::Mat& rgb) const {
  const int K = options_.segments_per_side;
  double sum = 0;
  for (const Line& line : lines_) {
    double inside = 0, outside = 0;
    for (int o = -K; o <= -2; ++o) inside += foreground_probability(pixel_at(rgb, line.centre, line.normal, o + 0.5));
    for (int o = 1; o < K; ++o) outside += 1 - foreground_probability(pixel_at(rgb, line.centre, line.normal, o + 0.5));
    sum += (inside / (K - 1)) * (outside / (K - 1));
  }
  return lines_.empty() ? 0.0 : sum / lines_.size();
}

Status RegionTracker::track(const cv::Mat& rgb, const camera::PinholeCamera& camera,
                            const Eigen::Isometry3d& seed_T_C_O, TrackResult* result) {
  if (rgb.empty() || rgb.type() != CV_8UC3) return Status::Error("the frame is empty or not RGB8 (CV_8UC3)");
  if (rgb.cols != camera.width || rgb.rows != camera.height) {
    return Status::Error("the frame is " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) +
                         " but its camera says " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  const Eigen::Vector3d centre_C = seed_T_C_O * model_->centre_O();
  if (!seed_T_C_O.matrix().allFinite() || centre_C.z() <= 0) {
    return Status::Error("the seed puts the object behind the camera (its centre at z = " +
                         std::to_string(centre_C.z()) + " m)");
  }
  const int K = options_.segments_per_side;
  Eigen::Isometry3d T = seed_T_C_O;
  if (!initialized_) {
    lay_lines(camera, T, K + 1.0);
    if (static_cast<int>(lines_.size()) < kMinLines) {
      return Status::Error("the seed's contour is off the image (" + std::to_string(lines_.size()) + " lines)");
    }
    learn(rgb, 1.0, 1.0);
    initialized_ = true;
  }
  for (int scale : options_.scales) {
    for (int u = 0; u < options_.updates_per_scale; ++u) {
      if (!update(rgb, camera, scale, &T)) {
        return Status::Error("the contour left the image: " + std::to_string(lines_.size()) + " lines at scale " +
                             std::to_string(scale) + ", at least " + std::to_string(kMinLines) + " needed");
      }
    }
  }
  lay_lines(camera, T, K + 1.0);
  result->T_C_O = T;
  result->lines = static_cast<int>(lines_.size());
  result->confidence = separation(rgb);
  if (result->confidence >= options_.min_learning_confidence) {
    learn(rgb, options_.learning_rate_foreground, options_.learning_rate_background);
  }
  return Status::Ok();
}

}  // namespace pushflow::region_tracking
