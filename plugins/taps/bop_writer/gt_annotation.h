#pragma once
// Ground-truth annotation of one object in one image, as BOP's scene_gt_info.json defines it:
//
//   full silhouette  the model rasterized at its ground-truth pose, ignoring occlusion, on a canvas three times the
//                    image size (the image in the middle), so the part outside the image counts too;
//   visible mask     the renderer's mask of the box's visible pixels;
//   px_count_all     pixels of the full silhouette, including the part outside the image;
//   px_count_valid   full-silhouette pixels inside the image with a valid depth (> 0);
//   px_count_visib   visible pixels; visib_fract = px_count_visib / px_count_all;
//   bbox_obj         [x, y, w, h] of the full silhouette (may reach outside the image), bbox_visib of the visible
//                    mask; w = x_max - x_min as in the BOP toolkit; [-1, -1, -1, -1] when nothing is visible.
//
// The visible mask comes from the renderer and the silhouette from our own rasterizer, so their edges can differ by
// a pixel. A visible pixel is by definition part of the silhouette, so the in-image silhouette is the union of both:
// the visible mask is then always inside the full mask, and visib_fract never exceeds 1.

#include <camera/pinhole_camera.h>
#include <object_model/triangle_mesh.h>

#include <Eigen/Geometry>

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace pushflow::bop {

struct GtInfo {
  std::array<int, 4> bbox_obj{-1, -1, -1, -1};
  std::array<int, 4> bbox_visib{-1, -1, -1, -1};
  int64_t px_count_all = 0;
  int64_t px_count_valid = 0;
  int64_t px_count_visib = 0;
  double visib_fract = 0.0;
};

// The model's silhouette at pose T_C_O (metres) on the 3x canvas: CV_8UC1, 255 inside, size (3 width) x (3 height),
// image pixel (u, v) at canvas pixel (u + width, v + height). Triangles are clipped at a near plane just in front of
// the camera, so a model partly behind it still renders.
cv::Mat rasterize_silhouette(const object_model::TriangleMesh& mesh, const Eigen::Isometry3d& T_C_O,
                             const camera::PinholeCamera& K);

// Inputs: the 3x-canvas silhouette (from rasterize_silhouette), the visible mask (CV_8UC1, nonzero = visible,
// image size) and the depth image (CV_32FC1 or CV_16UC1, image size, 0 = no measurement; may be empty, which counts
// every pixel as valid). Output: the annotation; *full_mask gets the in-image full silhouette (CV_8UC1, 0/255).
GtInfo compute_gt_info(const cv::Mat& silhouette_canvas, const cv::Mat& visible_mask, const cv::Mat& depth,
                       cv::Mat* full_mask);

// BOP bounding box [x, y, x_max - x_min, y_max - y_min] of the nonzero pixels, shifted by -offset; [-1,-1,-1,-1] when
// there are none.
std::array<int, 4> bop_bbox_of(const cv::Mat& mask, cv::Point offset = {0, 0});

}  // namespace pushflow::bop
