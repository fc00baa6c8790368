#pragma once
// A sparse-viewpoint region tracker after Stoiber et al. (SRT3D, IJCV 2022): the pose of a known object in a colour
// image from the colour statistics on either side of its projected contour, seeded by a pose (the loop's
// prediction). No network and no training data.
//
// Each update takes the contour model's view nearest to the camera's direction, projects its points and their
// normals, and lays a correspondence line across the contour at each: 2 * segments_per_side segments of `scale`
// pixels along the normal, centred on the projected point. Colour histograms of the object (foreground) and its
// surroundings (background) give each segment a probability of being the object; with smoothed step functions for
// the contour, that gives each line a distribution of where along it the contour lies. Its mean and variance are a
// measurement of how far the contour must move along the line. A Gauss-Newton step with Tikhonov regularisation
// moves the pose (a twist in the camera frame) to match every line at once, weighted by the inverse variances; the
// scale goes coarse to fine (5, 3, 2, 1 pixels per segment by default), two steps each. After the last step the
// histograms learn from the frame at the new pose (learning rates, as SRT3D's online update), unless its
// confidence is below min_learning_confidence.
//
// The confidence in [0, 1] is how well the histograms known before this frame separate object from surroundings
// along the final lines: the mean, over lines, of the object probability inside the contour times the background
// probability outside. A pose off the object, or an object the histograms no longer describe, scores low.
//
// Not thread-safe: one tracker per node. Cost: about 1 ms a frame at the defaults (perception_benchmark).

#include "camera/pinhole_camera.h"
#include "region_tracking/contour_model.h"

#include <pushflow/status.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <vector>

namespace pushflow::region_tracking {

struct RegionTrackerOptions {
  std::vector<int> scales = {5, 3, 2, 1};  // pixels per line segment, coarse to fine
  int updates_per_scale = 2;               // Gauss-Newton steps at each scale, the lines laid anew for each
  int segments_per_side = 8;               // segments of a line inside and outside the contour
  int histogram_bits = 4;                  // bits per colour channel: 2^(3 bits) bins per histogram
  double learning_rate_foreground = 0.2;   // share of a frame's colours in the histograms after it
  double learning_rate_background = 0.2;
  double min_learning_confidence = 0.5;    // a frame teaches the histograms only at this confidence or more: one
                                           // off the object would teach them its surroundings
  double step_amplitude = 0.43;            // smoothed step h_f(x) = 1/2 - amplitude * tanh(x / (2 slope)),
  double step_slope = 0.5;                 //   x in segments outward from the contour
  double min_variance_segments = 0.25;     // floor of a line's variance, segments^2
  double regularization_rotation = 10;     // Tikhonov weights of the twist, 1/rad^2 and 1/m^2: a light prior
  double regularization_translation = 1e3; //   against the step, the lines' inverse variances weigh far more

  Status validate() const;
};

struct TrackResult {
  Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
  double confidence = 0;  // [0, 1], see above
  int lines = 0;          // correspondence lines of the last update
};

class RegionTracker {
 public:
  RegionTracker(std::shared_ptr<const ContourModel> model, RegionTrackerOptions options);

  // Refines `seed_T_C_O` in `rgb` (CV_8UC3, the camera's size). The first call, and the first after reset(),
  // learns the histograms from the seed before tracking. Errors: an empty or non-RGB8 image, one of another size
  // than the camera, a seed with the object behind the camera or off the image (too few lines).
  Status track(const cv::Mat& rgb, const camera::PinholeCamera& camera, const Eigen::Isometry3d& seed_T_C_O,
               TrackResult* result);
  // Forgets the colour histograms: the next track() starts from its seed's colours.
  void reset() { initialized_ = false; }
  bool initialized() const { return initialized_; }
  const RegionTrackerOptions& options() const { return options_; }

 private:
  struct Line {
    Eigen::Vector3d X_C;      // the contour point in the camera frame
    Eigen::Vector2d centre;   // its projection, px
    Eigen::Vector2d normal;   // the contour's outward image normal, unit
    Eigen::RowVector3d along; // d (displacement along the normal, px) / d X_C
  };

  // Projects the nearest view's points at T_C_O; lines whose `reach_px` either side leaves the image are dropped.
  void lay_lines(const camera::PinholeCamera& camera, const Eigen::Isometry3d& T_C_O, double reach_px);
  // The object probability of a pixel from the histograms.
  double foreground_probability(const cv::Vec3b& rgb) const;
  int bin(const cv::Vec3b& rgb) const;
  // One Gauss-Newton step at `scale`; false when too few lines carried a measurement.
  bool update(const cv::Mat& rgb, const camera::PinholeCamera& camera, int scale, Eigen::Isometry3d* T_C_O);
  // Histograms from the lines at the current pose, blended in at the given rates (1: replaced).
  void learn(const cv::Mat& rgb, double rate_foreground, double rate_background);
  double separation(const cv::Mat& rgb) const;

  std::shared_ptr<const ContourModel> model_;
  RegionTrackerOptions options_;
  bool initialized_ = false;
  std::vector<float> foreground_, background_;  // normalised histograms
  std::vector<Line> lines_;
  std::vector<double> step_table_;              // h_f at (segment - boundary) offsets, see update()
};

}  // namespace pushflow::region_tracking
