#pragma once
// The maths of the prediction-based Region of Interest (thesis eqs. 3-7): project the object's 3D bounding box with
// K, take the 2D box of the corners, square it, pad it. Pixel convention: roi/roi_geometry.h.

#include "camera/pinhole_camera.h"
#include "roi/roi_geometry.h"

#include <Eigen/Geometry>

#include <array>

namespace pushflow::roi {

// A rectangle in continuous pixel-centre coordinates.
struct ImageBox {
  double u_min = 0, v_min = 0, u_max = 0, v_max = 0;
  double width() const { return u_max - u_min; }
  double height() const { return v_max - v_min; }
};

enum class Visibility {
  kInFront,             // every corner in front of the near plane
  kClippedAtNearPlane,  // part of the box is behind the near plane; the box of the part in front is used
  kBehindCamera,        // nothing in front of the near plane
};

struct ProjectedBox {
  Visibility visibility = Visibility::kBehindCamera;
  ImageBox box;  // meaningless when kBehindCamera
};

// Corners of a box (corner k takes the max of axis a where bit a of k is set, as in
// TriangleMesh::bounding_box_corners_m) in the camera frame, projected. The part of the box in front of the plane
// z = near_plane_m is a convex polytope whose vertices are the corners in front plus the points where the box's
// 12 edges cross the plane, so the 2D box of their projections is exact even when the box is partly behind.
ProjectedBox project_box(const std::array<Eigen::Vector3d, 8>& corners_C, const camera::PinholeCamera& camera,
                         double near_plane_m);

// The thesis' square and pad: a square of side max(width, height) * pad_ratio with the box's centre, at least one
// pixel wide, shown as size x size RoI pixels.
RoiGeometry square_and_pad(const ImageBox& box, double pad_ratio, int size);

// Whether `box` and the image's pixels ([-0.5, width - 0.5] x [-0.5, height - 0.5]) overlap.
bool overlaps_image(const ImageBox& box, int width, int height);

}  // namespace pushflow::roi
