#pragma once
// Ground-truth code maps by CPU ray casting: each cell of a map over a RoI shoots one ray through its centre (see
// roi_geometry.h) into the object mesh; the first hit's class is that of the nearest code book point. Used for the
// render_codes ablation and for training labels; no GPU and no OpenGL.

#include "surface_codes/code_book.h"
#include "camera/pinhole_camera.h"
#include "surface_codes/nearest_point_index.h"
#include "roi/roi_geometry.h"
#include "object_model/mesh_ray_caster.h"
#include "object_model/triangle_mesh.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace pushflow::surface_codes {

using camera::PinholeCamera;
using object_model::TriangleMesh;
using roi::RoiGeometry;

struct RenderedCodeMap {
  cv::Mat class_map;        // CV_32SC1, the class of the surface seen by each cell, kNoClass where none
  cv::Mat surface_points_m; // CV_32FC3, the hit point in the object frame, NaN where none
};

class CodeMapRenderer {
 public:
  // `mesh_O` in metres, object frame; `book` built for that mesh. Cost: O(triangles) per ray, fine for box-like
  // models with up to a few thousand triangles.
  CodeMapRenderer(TriangleMesh mesh_O, const CodeBook& book);

  RenderedCodeMap render(const Eigen::Isometry3d& T_C_O, const PinholeCamera& camera, const RoiGeometry& roi,
                         int map_size) const;

  // Class of the code book point nearest to a surface point (object frame), kNoClass for an empty book.
  int class_of(const Eigen::Vector3f& p_O) const { return index_.size() ? index_.nearest(p_O) : -1; }

 private:
  object_model::MeshRayCaster rays_;
  NearestPointIndex index_;
};

}  // namespace pushflow::surface_codes
