#pragma once
// The drawing of pose_overlay: a pose's box wireframe and axes projected into a frame, the RoI square, an inset of
// the RoI crop, a legend and a caption line. All on a BGR8 (CV_8UC3) image, in the pixel-centre coordinates of
// roi/roi_geometry.h (the ones K projects into); lines are drawn anti-aliased with sub-pixel positions.

#include "camera/pinhole_camera.h"
#include "roi/roi_geometry.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace pushflow::pose_overlay {

// BGR colours of the overlay (the legend uses the same).
inline const cv::Scalar kRoiColour{0, 255, 255};       // yellow
inline const cv::Scalar kEstimateColour{0, 255, 0};    // green
inline const cv::Scalar kTruthColour{0, 0, 255};       // red
inline const cv::Scalar kAxisColours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};  // x red, y green, z blue

// Parts of the scene nearer to the camera than this (metres) are cut away before projecting.
inline constexpr double kNearPlaneM = 0.05;

// Cuts the segment a-b (image pixels) to the rectangle [x_min, x_max] x [y_min, y_max] (Liang-Barsky). Returns
// false when no part of it is inside; a and b are then unchanged.
bool clip_segment(Eigen::Vector2d* a, Eigen::Vector2d* b, double x_min, double y_min, double x_max, double y_max);

// Draws the 3D segment p-q (camera frame, metres) projected by `camera`: the part behind z = kNearPlaneM is cut
// away, and the rest is clipped to a margin around the image so huge projections stay drawable. Returns whether
// anything was drawn.
bool draw_segment_3d(cv::Mat& bgr, const Eigen::Vector3d& p_C, const Eigen::Vector3d& q_C,
                     const camera::PinholeCamera& camera, const cv::Scalar& colour, int thickness);

// The 12 edges of a box given by its 8 corners in the camera frame, indexed as TriangleMesh::bounding_box_corners_m
// (corner k takes the max of axis a where bit a of k is set). Returns the number of edges drawn.
int draw_box_wireframe(cv::Mat& bgr, const std::array<Eigen::Vector3d, 8>& corners_C,
                       const camera::PinholeCamera& camera, const cv::Scalar& colour, int thickness);

// The x, y and z axes of the object frame (kAxisColours), `length_m` long, from its origin.
void draw_axes(cv::Mat& bgr, const Eigen::Isometry3d& T_C_O, double length_m,
               const camera::PinholeCamera& camera, int thickness);

// The outline of the image square a RoI covers (its outer edge: RoiGeometry::left_edge() .. + side_px()).
void draw_roi_square(cv::Mat& bgr, const roi::RoiGeometry& roi, const cv::Scalar& colour, int thickness);

// The image square of `roi`, resampled bilinearly to side_px x side_px (parts outside the image are black).
cv::Mat crop_square(const cv::Mat& image, const roi::RoiGeometry& roi, int side_px);

// Copies `inset` into the top-right corner of `bgr`, 8 px from the edges, framed in `frame_colour`, with a small
// label above it. Does nothing when it does not fit.
void paste_inset(cv::Mat& bgr, const cv::Mat& inset, const cv::Scalar& frame_colour, const std::string& label);

struct LegendEntry {
  std::string label;
  std::vector<cv::Scalar> colours;  // one swatch segment per colour
};
// A box at the top-left corner with one line per entry: its swatch, then its label.
void draw_legend(cv::Mat& bgr, const std::vector<LegendEntry>& entries);

// One line of text along the bottom of the image, white on a dark band.
void draw_caption(cv::Mat& bgr, const std::string& text);

}  // namespace pushflow::pose_overlay
