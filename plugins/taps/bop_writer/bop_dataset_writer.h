#pragma once
// Writes a dataset in the BOP format (https://github.com/thodan/bop_toolkit/blob/master/docs/bop_datasets_format.md)
// for one object:
//
//   <output_dir>/camera.json
//   <output_dir>/models/models_info.json, obj_<id>.ply (+ its texture file)
//   <output_dir>/<split>/<scene>/scene_camera.json, scene_gt.json, scene_gt_info.json
//   <output_dir>/<split>/<scene>/rgb/<im>.png, depth/<im>.png, mask/<im>_000000.png, mask_visib/<im>_000000.png
//   <output_dir>/test_targets_bop19.json
//
// Poses in the files are model-to-camera (cam_R_m2c row-major, cam_t_m2c in mm) and world-to-camera (cam_R_w2c,
// cam_t_w2c). Depth PNGs are uint16: depth in mm = value * depth_scale; depths that do not fit are written as 0.
//
// Usage: open() once (checks the folder, writes the models), then per frame annotate() and write(), and close().
// The scene JSON files are rewritten every `flush_every_frames` frames and at close(), each through a temporary
// file and a rename, so an interrupted run leaves readable files for the frames written so far.

#include "gt_annotation.h"

#include <object_model/triangle_mesh.h>

#include <pushflow/status.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::bop {

enum class Split { kTrain, kTest };
const char* split_folder(Split split);

struct BopDatasetOptions {
  std::string output_dir = "./dataset";
  std::string model_ply;  // the object's ASCII PLY, in mm
  int obj_id = 1;
  double depth_scale = 0.1;  // mm per depth PNG unit (0.1: 0.1 mm steps up to 6.55 m)
  bool overwrite = false;    // replace an existing dataset in output_dir (its BOP files and folders only)
  int flush_every_frames = 50;
};

// One rendered frame and its ground truth. Metres and the frames of the rest of the project (T_a_b maps b to a).
struct BopFrame {
  cv::Mat rgb;           // CV_8UC3, RGB order
  cv::Mat depth_m;       // CV_32FC1, metres along the camera z axis, 0 = no hit
  cv::Mat visible_mask;  // CV_8UC1, nonzero where the object is visible
  camera::PinholeCamera K;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
};

// The annotation of a frame, computed before deciding whether to keep it (the decision needs visib_fract).
struct Annotation {
  Eigen::Matrix3d R_C_O = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_C_O_mm = Eigen::Vector3d::Zero();
  GtInfo info;
  cv::Mat full_mask;  // in-image full silhouette, CV_8UC1 0/255
};

class BopDatasetWriter {
 public:
  // Errors: unusable output_dir (a file, not creatable, not writable), an existing dataset there without overwrite,
  // an unreadable model or a texture it names that is missing.
  Status open(const BopDatasetOptions& options);

  // Checks the frame (sizes, types, finite poses, intrinsics unchanged since the first frame) and annotates it.
  Status annotate(const BopFrame& frame, Annotation* annotation) const;

  // Writes the frame's images and records its annotations in scene `scene_id` of `split`. *im_id (optional) gets the
  // image id, counted per scene over both splits (so ids never collide and keep the order of capture).
  Status write(Split split, int scene_id, const BopFrame& frame, const Annotation& annotation, int* im_id = nullptr);

  // Rewrites the JSON files of scenes that changed since the last flush.
  Status flush();
  // Flushes and writes test_targets_bop19.json. Safe to call more than once.
  Status close();

  int64_t images_written(Split split) const { return split == Split::kTrain ? n_train_ : n_test_; }
  int64_t images_written() const { return n_train_ + n_test_; }
  // Depth pixels beyond the uint16 range at depth_scale, written as 0 (reported so a bad depth_scale shows).
  int64_t depth_pixels_out_of_range() const { return depth_out_of_range_; }
  // The object model, in metres.
  const object_model::TriangleMesh& mesh() const { return mesh_; }
  const BopDatasetOptions& options() const { return options_; }

 private:
  struct ImageRecord {
    int im_id = 0;
    Eigen::Matrix3d R_C_W;
    Eigen::Vector3d t_C_W_mm;
    Eigen::Matrix3d R_C_O;
    Eigen::Vector3d t_C_O_mm;
    GtInfo info;
  };
  struct SceneRecord {
    std::vector<ImageRecord> images;
    bool dirty = false;
  };
  using SceneKey = std::pair<Split, int>;

  Status prepare_output_dir();
  Status write_models();
  Status write_camera(const camera::PinholeCamera& K);
  Status write_scene_json(const SceneKey& key, const SceneRecord& scene) const;
  std::string scene_dir(const SceneKey& key) const;

  BopDatasetOptions options_;
  object_model::TriangleMesh mesh_;
  std::string texture_file_;  // named by the PLY header, empty when none
  bool opened_ = false;
  bool camera_written_ = false;
  camera::PinholeCamera camera_;
  std::map<SceneKey, SceneRecord> scenes_;
  std::map<int, int> next_im_id_;  // per scene id
  int64_t n_train_ = 0, n_test_ = 0;
  int64_t frames_since_flush_ = 0;
  int64_t depth_out_of_range_ = 0;
};

// Writes `text` to `path` through `path`.tmp and a rename.
Status write_text_file_atomically(const std::string& path, const std::string& text);

// Metric depth (CV_32FC1, m) to a BOP depth PNG image (CV_16UC1, value * depth_scale = mm). Returns the number of
// pixels with a depth too large for uint16, which become 0 like pixels without depth.
int64_t depth_to_bop_png(const cv::Mat& depth_m, double depth_scale, cv::Mat* depth_png);

}  // namespace pushflow::bop
