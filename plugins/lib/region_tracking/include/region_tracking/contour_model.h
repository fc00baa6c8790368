#pragma once
// The region tracker's object model, a sparse viewpoint model (Stoiber et al., SRT3D): for each viewpoint of a
// geodesic sphere around the object, points sampled along the silhouette's contour as the object is seen from there,
// each with its object-frame position and the contour's outward normal. Tracking then needs no rendering: it takes
// the view nearest to the camera's direction and projects that view's points.
//
// Built from the object's mesh by ray casting (object_model::MeshRayCaster): each view is a perspective image of the
// mesh from sphere_radius_m away; the external contours of its silhouette are sampled evenly, a point's position is
// the surface its pixel's ray hits, and its normal is the contour's image normal, outwards, turned into the object
// frame. Saved and loaded as a binary asset (*.pfcontour) that names the mesh it came from by its SHA-256, so a node
// can refuse a model of another mesh.

#include "object_model/triangle_mesh.h"

#include <pushflow/status.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pushflow::region_tracking {

struct ContourPoint {
  Eigen::Vector3f p_O;  // on the contour generator, object frame, m
  Eigen::Vector3f n_O;  // the contour's outward normal, object frame, unit
};

struct ContourView {
  Eigen::Vector3f direction_O;  // unit, from the model's centre towards the viewpoint
  std::vector<ContourPoint> points;
};

struct ContourModelOptions {
  int sphere_subdivisions = 3;   // the icosahedron subdivided this often: 10 * 4^n + 2 viewpoints (642 at 3)
  int points_per_view = 200;     // contour points sampled per view
  double sphere_radius_m = 0.8;  // the viewpoints' distance from the model's centre
  int image_size_px = 400;       // each view's silhouette image, square; it spans the model's bounding sphere

  Status validate() const;
};

class ContourModel {
 public:
  // Builds the model of `mesh` (object frame, metres); `mesh_sha256` is stored to name it.
  static Status build(const object_model::TriangleMesh& mesh, const ContourModelOptions& options,
                      const std::string& mesh_sha256, ContourModel* model);
  // Writes / reads a .pfcontour file; errors name the file and what is wrong (truncated, not a contour model, ...).
  Status save(const std::string& path) const;
  static Status load(const std::string& path, ContourModel* model);

  // The view whose direction is nearest to the camera's, seen from the model's centre (object frame).
  const ContourView& nearest_view(const Eigen::Vector3d& camera_position_O) const;

  const std::vector<ContourView>& views() const { return views_; }
  const Eigen::Vector3d& centre_O() const { return centre_O_; }
  const std::string& mesh_sha256() const { return mesh_sha256_; }
  const ContourModelOptions& options() const { return options_; }

 private:
  ContourModelOptions options_;
  Eigen::Vector3d centre_O_ = Eigen::Vector3d::Zero();  // the centre of the mesh's bounding box
  std::string mesh_sha256_;
  std::vector<ContourView> views_;
};

// The unit directions of the geodesic sphere: the icosahedron's vertices, its faces subdivided `subdivisions` times.
std::vector<Eigen::Vector3d> geodesic_directions(int subdivisions);

// The camera of a viewpoint: at centre + radius * direction, its z axis towards the centre (x right, y down, as
// every camera here), as T_O_C.
Eigen::Isometry3d viewpoint_pose(const Eigen::Vector3d& direction_O, const Eigen::Vector3d& centre_O, double radius_m);

}  // namespace pushflow::region_tracking
