#pragma once
// render_codes: ABLATION / UPPER BOUND correspondence source, not the default estimator. It renders the ground-truth
// ZebraPose code map of the object in the RoI from the simulator's true object pose, optionally corrupts it, and
// decodes it exactly as the network's output would be decoded. It answers "how good can RoI + PnP be with a perfect
// (or a known-noisy) code network", and needs ground truth, so it runs only in simulation.
//
//   inputs:  roi              pushflow::RoiFrame  the RoI the codes are computed over, with the frame's camera (K,
//                                                 T_W_C); drives the node
//            object_pose      msg::Pose           T_W_O ground truth, e.g. sim_world.object_pose_gt (interpolated
//                                                 at the RoI's time)
//   outputs: correspondences  msg::Correspondences  image pixels (u, v) <-> object points (x, y, z), stamped with the
//                                               RoI's time, with the frame's camera; empty when the RoI is invalid
//                                               or an input is missing
//
// Per RoI: each cell of the (roi.size / output_stride)^2 map casts one ray through its centre (pixel convention of
// roi/roi_geometry.h) into the mesh in the object frame (CPU); the first hit takes the class of the
// nearest code book point. Then bits flip inside the mask with probabilities ramping linearly from
// bit_flip_prob_first (most significant bit) to bit_flip_prob_last (finest bit), the mask erodes by
// mask_erosion_cells, and surface_codes::decode_code_map turns every mask cell with a non-empty class into a pair.
//
// Example config:
//   node {
//     name: "codes" plugin: "render_codes"
//     param { key: "bit_flip_prob_last" value: "0.3" }
//     input { port: "roi" from: "roi.roi" }
//     input { port: "object_pose" from: "world.object_pose_gt" }
//   }

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include "surface_codes/code_book.h"
#include "surface_codes/code_map_renderer.h"

#include <memory>
#include <random>
#include <string>

namespace pushflow::render_codes {

class RenderCodesNode : public Node {
 public:
  struct Options {
    std::string model = "obj_000001.ply";                                // object model PLY the rays hit
    double model_metres_per_unit = 0.001;                                // metres per model unit
    std::string codes = "obj_000001.pfcodes";                            // surface code book of that model
    int output_stride = 2;                                               // RoI pixels per code map cell
    double bit_flip_prob_first = 0.0;                                    // flip probability of the first bit
    double bit_flip_prob_last = 0.0;                                     // ... of the finest bit (linear between)
    int mask_erosion_cells = 0;                                          // mask erosion radius, code map cells
  };

  RenderCodesNode();
  const Options& options() const { return options_; }

  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

  InputPort<RoiFrame> roi_port() const { return roi_; }
  InputPort<msg::Pose> object_pose_port() const { return object_pose_; }
  OutputPort<msg::Correspondences> correspondences_port() const { return correspondences_; }

 private:
  // Emits an empty set of correspondences (so consumers see every RoI answered) and logs why, sparingly.
  void emit_empty(ProcessContext& ctx, const RoiFrame& roi, const std::string& why);

  InputPort<RoiFrame> roi_;
  InputPort<msg::Pose> object_pose_;
  OutputPort<msg::Correspondences> correspondences_;

  Options options_;

  surface_codes::CodeBook book_;
  std::unique_ptr<surface_codes::CodeMapRenderer> renderer_;
  std::vector<double> flip_probability_;
  std::mt19937_64 rng_;
  int64_t rois_ = 0, empty_ = 0, pairs_ = 0;
};

}  // namespace pushflow::render_codes
