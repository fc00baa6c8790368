#pragma once
// 2D-3D correspondences in structure-of-arrays layout: one contiguous array per coordinate, so the RANSAC scoring
// loop reads memory linearly and the compiler can vectorize it.

#include "camera/pinhole_camera.h"

#include <cstddef>
#include <vector>

namespace pushflow::pnp_solver {

// The camera model: camera::PinholeCamera (plugins/lib/camera), the one every stage uses.
using camera::PinholeCamera;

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
