#pragma once
// Rays against an object model's triangles: the first surface a ray meets. CPU only, O(triangles) per ray behind a
// bounding-box test, which suits box-like models of up to a few thousand triangles. Both faces of a triangle count
// (a mesh's winding is not trusted). Used for ground-truth code maps (surface_codes) and the silhouettes of the
// region tracker's contour model (region_tracking).

#include "object_model/triangle_mesh.h"

#include <Eigen/Core>

namespace pushflow::object_model {

class MeshRayCaster {
 public:
  explicit MeshRayCaster(TriangleMesh mesh_O);

  // Distance along `direction` (in units of its length) from `origin` to the first triangle hit, both in the object
  // frame; negative when the ray misses the mesh.
  double first_hit(const Eigen::Vector3d& origin_O, const Eigen::Vector3d& direction_O) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  TriangleMesh mesh_;
  Eigen::Vector3d box_min_, box_max_;
};

}  // namespace pushflow::object_model
