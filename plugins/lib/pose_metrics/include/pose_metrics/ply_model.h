#pragma once
// PLY meshes in the file's units: read with the project's one PLY reader (object_model::read_ply_mesh: ASCII and
// binary little-endian, vertex positions of any vertex layout, polygons split into triangle fans), and a writer.

#include <pushflow/status.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

struct PlyModel {
  std::vector<Eigen::Vector3d> vertices;         // in the file's units (millimetres for BOP models)
  std::vector<std::array<int, 3>> triangles;     // vertex indices
};

// Reads `path` (a mesh with at least one face). Errors name the file and what is wrong (unsupported format,
// malformed header, body ending early in element 'vertex' #n, a face index out of range, no faces).
Status read_ply(const std::string& path, PlyModel* model);

// Writes an ASCII PLY with vertices and triangles only (for tests and for tools that export sampled points).
Status write_ply(const std::string& path, const PlyModel& model);

}  // namespace pushflow::pose_metrics
