#pragma once
// The frame list of one split of a BOP dataset, read and checked up front so that a dataset with a missing or broken
// file fails when the graph opens, with the file named, and never halfway through a run.
//
// Inputs (files of <dataset_dir>, the layout plugins/taps/bop_writer writes and the BOP toolkit reads):
//   camera.json                              image size
//   <split>/<scene>/scene_camera.json        cam_K; cam_R_w2c, cam_t_w2c (mm) when the dataset has world poses
//   <split>/<scene>/scene_gt.json            cam_R_m2c (row-major), cam_t_m2c (mm), obj_id
//   <split>/<scene>/scene_gt_info.json       visib_fract (read only when min_visib_fract > 0)
//   <split>/<scene>/rgb/<im_id %06d>.png     the image (.jpg accepted when there is no .png)
// Scenes are the split's subfolders whose names are numbers, in numeric order; images in id order.

#include <pushflow/status.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pushflow::bop_player {

struct BopSplitOptions {
  std::string dataset_dir;
  std::string split = "test";
  std::vector<int> scenes;       // empty: every scene of the split
  int obj_id = 1;                // the object whose instance each frame carries
  double min_visib_fract = 0.1;  // instances less visible are skipped (BOP's test targets: 0.1); 0: no filter
  int64_t max_images = 0;        // 0: all
};

// One image with the chosen instance of obj_id. Lengths in metres.
struct BopFrame {
  int scene_id = 0;
  int im_id = 0;
  std::string rgb_path;
  int width = 0, height = 0;  // from camera.json
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();  // identity when the dataset has no cam_R_w2c
  Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
  double visib_fract = 1.0;  // 1 when not read
};

struct BopSplitCounts {
  int scenes = 0;
  int images_annotated = 0;     // images with an instance of obj_id
  int skipped_visibility = 0;   // of those, images whose instances were all below min_visib_fract
  int extra_instances = 0;      // further instances of obj_id in an image (each frame carries the first)
};

// Reads the frame list. Every error names the file (and image) at fault; an empty list is an error too.
Status load_bop_split(const BopSplitOptions& options, std::vector<BopFrame>* frames, BopSplitCounts* counts);

}  // namespace pushflow::bop_player
