#pragma once
// A triangle mesh of an object model, in metres and in the object frame O, read from a PLY file.

#include <pushflow/status.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace pushflow::object_model {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;            // object frame O, metres
  std::vector<std::array<int, 3>> triangles;          // indices into vertices_m

  // Axis-aligned bounding box of the vertices (object frame). Undefined for an empty mesh.
  Eigen::Vector3d min_corner_m() const;
  Eigen::Vector3d max_corner_m() const;
  // The 8 corners of that box, in the order of the bits (x, y, z) of the corner index: corner k takes max in the
  // axis a where bit a of k is set.
  std::array<Eigen::Vector3d, 8> bounding_box_corners_m() const;
  double surface_area_m2() const;
};

// Reads an ASCII or binary little-endian PLY file with a `vertex` element (x, y, z; other properties are skipped)
// and a `face` element (vertex_indices / vertex_index lists; polygons are fanned into triangles). Coordinates are
// multiplied by `metres_per_unit` (0.001 for BOP models in millimetres).
//
// Errors (file missing, unsupported format, malformed header or body, index out of range, no triangles) name the
// file and the problem.
pushflow::Status read_ply_mesh(const std::string& path, double metres_per_unit, TriangleMesh* mesh);

// The object model that a node's parameter `param` names: `model` is a path or a shared asset name
// ("obj_000001.ply", found through pushflow::resolve_path, so $PUSHFLOW_ASSETS_DIR describes the object to every
// node), read as read_ply_mesh does. Errors start with "parameter '<param>': ". *path, when not null, is the file
// read.
pushflow::Status read_object_model(const std::string& model, double metres_per_unit, const std::string& param,
                                   TriangleMesh* mesh, std::string* path = nullptr);

}  // namespace pushflow::object_model
