#pragma once
// The model points ADD is averaged over, and the object diameter that normalizes it.

#include "pose_metrics/ply_model.h"

#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::pose_metrics {

// `count` points spread uniformly over the mesh surface (area-weighted triangles, fixed seed: the same points on
// every run). A coarse CAD model such as a box has only its corners as vertices, and an average over corners alone
// would weight the error at the extremities; surface samples weight the whole object. A model without faces
// returns its vertices.
std::vector<Eigen::Vector3d> sample_surface_points(const PlyModel& model, int count, uint64_t seed = 1);

// The largest distance between two vertices (the BOP definition of the diameter), in the model's units.
double model_diameter(const PlyModel& model);

// Reads a PLY in millimetres (the BOP convention) and returns surface samples in metres, plus the diameter in
// metres.
Status load_model_points_m(const std::string& ply_path, int count, std::vector<Eigen::Vector3d>* points_m,
                           double* diameter_m);

}  // namespace pushflow::pose_metrics
