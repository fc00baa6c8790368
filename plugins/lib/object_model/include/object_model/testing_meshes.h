#pragma once
// Test fixtures: an axis-aligned box mesh centred on the origin, as a TriangleMesh and as PLY text.

#include "object_model/triangle_mesh.h"

#include <fstream>
#include <sstream>
#include <string>

namespace pushflow::object_model::testing {

// 8 corners (corner k takes +half in axis a where bit a of k is set) and 12 outward triangles.
inline TriangleMesh make_box_mesh(double dx_m, double dy_m, double dz_m) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices_m.emplace_back((k & 1 ? 0.5 : -0.5) * dx_m, (k & 2 ? 0.5 : -0.5) * dy_m,
                                 (k & 4 ? 0.5 : -0.5) * dz_m);
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

// The same box as an ASCII PLY in millimetres with quads, normals-free, written to `path`.
inline void write_box_ply_mm(const std::string& path, double dx_mm, double dy_mm, double dz_mm) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\ncomment test box\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < 8; ++k) {
    out << (k & 1 ? 0.5 : -0.5) * dx_mm << " " << (k & 2 ? 0.5 : -0.5) * dy_mm << " "
        << (k & 4 ? 0.5 : -0.5) * dz_mm << "\n";
  }
  out << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
}

}  // namespace pushflow::object_model::testing
