#pragma once
// What BOP's models/ folder needs beyond the mesh itself: the fields of models_info.json, and the name of the
// texture file a PLY model refers to (so it can be copied beside the model).

#include <pushflow/status.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pushflow::bop {

// One entry of models_info.json, in the units of the vertices given.
struct ModelInfo {
  double diameter = 0.0;  // largest distance between two vertices
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

// Exact diameter by comparing every pair of vertices (O(n^2): fine for the project's models, up to ~20k vertices).
ModelInfo compute_model_info(const std::vector<Eigen::Vector3d>& vertices);

// The texture named by a "comment TextureFile <name>" line of a PLY header; *name is empty when there is none.
Status read_ply_texture_file(const std::string& ply_path, std::string* name);

}  // namespace pushflow::bop
