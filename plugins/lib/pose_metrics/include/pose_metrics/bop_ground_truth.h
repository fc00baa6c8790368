#pragma once
// Readers for the BOP ground-truth files a pose evaluation needs:
//   scene_gt.json:    {"<im_id>": [{"cam_R_m2c": [9 numbers, row-major], "cam_t_m2c": [3, mm], "obj_id": 1}, ...]}
//   models_info.json: {"<obj_id>": {"diameter": mm, ...}}

#include <pushflow/status.h>

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace pushflow::metrics {

struct GtPose {
  int im_id = 0;
  int obj_id = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
};

// Every annotated object instance of one scene, ordered by image id.
Status read_scene_gt(const std::string& path, std::vector<GtPose>* poses);

// obj_id -> diameter in millimetres.
Status read_models_info_diameters(const std::string& path, std::map<int, double>* diameters_mm);

}  // namespace pushflow::metrics
