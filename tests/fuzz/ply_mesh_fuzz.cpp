// libFuzzer harness: the project's PLY reader, object_model::read_ply_mesh (ASCII and binary little-endian; also
// behind pose_metrics::read_ply). Whatever the bytes, it returns a Status; an accepted mesh has vertices, triangles
// and only indices in range, and pose_metrics::write_ply of it reads back with the same triangles.
#include "fuzz_util.h"

#include <pose_metrics/ply_model.h>
#include <object_model/triangle_mesh.h>

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".ply");

  pushflow::object_model::TriangleMesh mesh;
  const pushflow::Status status = pushflow::object_model::read_ply_mesh(path, 0.001, &mesh);
  if (!status.ok()) {
    PUSHFLOW_FUZZ_CHECK(!status.message().empty());
    return 0;
  }
  PUSHFLOW_FUZZ_CHECK(!mesh.vertices_m.empty() && !mesh.triangles.empty());
  const int n = static_cast<int>(mesh.vertices_m.size());
  for (const auto& triangle : mesh.triangles) {
    for (int index : triangle) PUSHFLOW_FUZZ_CHECK(index >= 0 && index < n);
  }
  (void)mesh.surface_area_m2();
  (void)mesh.bounding_box_corners_m();

  // Written back as ASCII (finite vertices only: the writer prints what it is given), it reads back the same.
  pushflow::pose_metrics::PlyModel model;
  PUSHFLOW_FUZZ_CHECK(pushflow::pose_metrics::read_ply(path, &model).ok());
  for (const auto& v : model.vertices) {
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 1e30) return 0;
  }
  const std::string copy = path + ".copy.ply";
  PUSHFLOW_FUZZ_CHECK(pushflow::pose_metrics::write_ply(copy, model).ok());
  pushflow::pose_metrics::PlyModel again;
  PUSHFLOW_FUZZ_CHECK(pushflow::pose_metrics::read_ply(copy, &again).ok());
  std::remove(copy.c_str());
  PUSHFLOW_FUZZ_CHECK(again.vertices.size() == model.vertices.size() && again.triangles == model.triangles);
  return 0;
}
