#pragma once
// The two RoI outputs, made and emitted exactly as pose_to_bbox does, for every node that makes RoIs from a 2D box
// (pose_to_bbox from a projected prediction, cnn_detector from a full-frame detection), so that one replaces the
// other in a graph with one node edit.
//
// Order and stamps: a valid RoI emits `roi_image` first, then `roi`, both at the firing's stamp; an invalid one emits
// only `roi`. Consumers rely on the order: zebrapose wires roi EXACT and roi_image LATEST_BEFORE, so the image of a
// valid RoI must have arrived when its roi fires the node.

#include "roi_projection.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include "surface_codes/roi_geometry.h"

#include <string>

namespace pushflow::pose_to_bbox {

struct RoiOptions {
  double pad_ratio = 1.5;  // RoI side over the larger side of the 2D box
  int size = 256;          // RoI image side, pixels
  double pad_value = 0.0;  // value of RoI pixels outside the frame
};

struct RoiPorts {
  OutputPort<ImageFrame> roi_image;
  OutputPort<msg::Roi> roi;
};

// Squares and pads `box` (square_and_pad), crops and resizes `frame` there (crop_roi, bilinear), and emits
// roi_image (the crop, with the frame's camera) then roi (the geometry, valid, with `status`) at ctx.stamp_ns().
// Returns the geometry.
surface_codes::RoiGeometry emit_roi(ProcessContext& ctx, const RoiPorts& ports, const ImageFrame& frame,
                                    const ImageBox& box, const RoiOptions& options, const std::string& status);

// Emits roi with valid = false, `status` and `size` at ctx.stamp_ns(); no roi_image.
void emit_no_roi(ProcessContext& ctx, const RoiPorts& ports, int size, const std::string& status);

}  // namespace pushflow::pose_to_bbox
