#include "model_info.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pushflow::bop {

ModelInfo compute_model_info(const std::vector<Eigen::Vector3d>& vertices) {
  ModelInfo info;
  if (vertices.empty()) return info;
  Eigen::Vector3d lo = vertices.front(), hi = vertices.front();
  for (const Eigen::Vector3d& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  info.min = lo;
  info.size = hi - lo;
  double max_squared = 0.0;
  for (size_t i = 0; i < vertices.size(); ++i) {
    for (size_t j = i + 1; j < vertices.size(); ++j) {
      max_squared = std::max(max_squared, (vertices[i] - vertices[j]).squaredNorm());
    }
  }
  info.diameter = std::sqrt(max_squared);
  return info;
}

Status read_ply_texture_file(const std::string& ply_path, std::string* name) {
  name->clear();
  std::ifstream file(ply_path, std::ios::binary);
  PF_CHECK(file.good()) << "cannot open PLY model '" << ply_path << "'";
  std::string line;
  while (std::getline(file, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return Status::Ok();
    std::istringstream words(line);
    std::string keyword, kind;
    words >> keyword >> kind;
    if (keyword == "comment" && kind == "TextureFile") words >> *name;
  }
  return StatusBuilder() << "PLY model '" << ply_path << "' has no end_header";
}

}  // namespace pushflow::bop
