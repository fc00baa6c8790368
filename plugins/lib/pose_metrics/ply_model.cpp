#include "pose_metrics/ply_model.h"

#include <object_model/triangle_mesh.h>

#include <fstream>
#include <utility>

namespace pushflow::pose_metrics {

Status read_ply(const std::string& path, PlyModel* model) {
  object_model::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(object_model::read_ply_mesh(path, /*metres_per_unit=*/1.0, &mesh));  // keeps the file's units
  model->vertices = std::move(mesh.vertices_m);
  model->triangles = std::move(mesh.triangles);
  return Status::Ok();
}

Status write_ply(const std::string& path, const PlyModel& model) {
  std::ofstream out(path);
  PF_CHECK(out.good()) << "cannot write PLY file '" << path << "'";
  out << "ply\nformat ascii 1.0\nelement vertex " << model.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << model.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  out.precision(9);
  for (const Eigen::Vector3d& v : model.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : model.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  PF_CHECK(out.good()) << "error while writing '" << path << "'";
  return Status::Ok();
}

}  // namespace pushflow::pose_metrics
