#pragma once
// Dense, uniform sampling of a mesh surface: the point cloud that the surface codes are built on.

#include "object_model/triangle_mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pushflow::surface_codes {

using object_model::TriangleMesh;

// Draws `count` points uniformly over the surface area (a triangle is picked with probability proportional to its
// area, then a point uniformly inside it). The same seed gives the same points. Degenerate triangles get none.
std::vector<Eigen::Vector3f> sample_surface_points(const TriangleMesh& mesh, int64_t count, uint64_t seed);

}  // namespace pushflow::surface_codes
