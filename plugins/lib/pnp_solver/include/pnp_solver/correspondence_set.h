#pragma once
// 2D-3D correspondences in structure-of-arrays layout: one contiguous array per coordinate, so the RANSAC scoring
// loop reads memory linearly and the compiler can vectorize it.

#include <cstddef>
#include <vector>

namespace pushflow::pnp_solver {

// An ideal pinhole camera (no distortion): pixel = (fx X/Z + cx, fy Y/Z + cy) for a point (X, Y, Z) in the camera
// frame (OpenCV convention: x right, y down, z forward).
struct PinholeCamera {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

class CorrespondenceSet {
 public:
  // Keeps the capacity, so a set reused frame after frame stops allocating once it has seen its largest frame.
  void clear() {
    u_px.clear();
    v_px.clear();
    x_m.clear();
    y_m.clear();
    z_m.clear();
  }
  void reserve(std::size_t n) {
    u_px.reserve(n);
    v_px.reserve(n);
    x_m.reserve(n);
    y_m.reserve(n);
    z_m.reserve(n);
  }
  // Image pixel (u, v) observes object-frame point (x, y, z) in metres.
  void add(double u, double v, double x, double y, double z) {
    u_px.push_back(u);
    v_px.push_back(v);
    x_m.push_back(x);
    y_m.push_back(y);
    z_m.push_back(z);
  }
  std::size_t size() const { return u_px.size(); }

  std::vector<double> u_px, v_px;    // image coordinates, pixels
  std::vector<double> x_m, y_m, z_m;  // object-frame coordinates, metres
};

}  // namespace pushflow::pnp_solver
