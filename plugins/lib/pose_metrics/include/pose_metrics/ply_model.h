#pragma once
// A small reader for ASCII PLY meshes: vertex positions (any other vertex properties are skipped) and faces
// (polygons are split into triangle fans). Binary PLY is rejected with a message, not misread.

#include <pushflow/status.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace pushflow::metrics {

struct PlyModel {
  std::vector<Eigen::Vector3d> vertices;         // in the file's units (millimetres for BOP models)
  std::vector<std::array<int, 3>> triangles;     // vertex indices
};

// Reads `path`. Errors name the file and the line.
Status read_ply(const std::string& path, PlyModel* model);

// Writes an ASCII PLY with vertices and triangles only (for tests and for tools that export sampled points).
Status write_ply(const std::string& path, const PlyModel& model);

}  // namespace pushflow::metrics
