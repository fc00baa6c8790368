#pragma once
// Making the one RoI message (pushflow::RoiFrame, pushflow/image.h) from a 2D box in a camera frame, the same way for
// every node that makes RoIs: pose_to_bbox from a projected prediction, cnn_detector from a full-frame detection, so
// that one replaces the other in a graph with one node edit.

#include "roi/roi_geometry.h"
#include "roi/roi_projection.h"

#include <pushflow/image.h>
#include <pushflow/pushflow.h>

#include <string>

namespace pushflow::roi {

struct RoiOptions {
  double pad_ratio = 1.5;  // RoI side over the larger side of the 2D box
  int size = 256;          // RoI image side, pixels
  double pad_value = 0.0;  // value of RoI pixels outside the frame
};

// Squares and pads `box` (square_and_pad), crops and resizes `frame` there (crop_roi, bilinear): a valid RoI with
// `status`, the crop and the frame's camera, stamped `stamp_ns`.
RoiFrame make_roi(const ImageFrame& frame, const ImageBox& box, const RoiOptions& options, const std::string& status,
                  int64_t stamp_ns);

// No RoI for this frame: valid = false with `status` (why) and `size`, no crop, and the frame's camera (empty when
// there is no frame), stamped `stamp_ns`.
RoiFrame make_no_roi(const msg::CameraInfo& camera, int size, const std::string& status, int64_t stamp_ns);

// make_no_roi for the frame of the firing, in a node that counts why frames have no RoI: increments *count (the
// reason's counter) and logs the first three of a reason and every 100th, naming the frame's stamp and `status`.
RoiFrame no_roi_for_frame(ProcessContext& ctx, const ImageFrame& frame, int size, const std::string& status,
                          int64_t* count);

}  // namespace pushflow::roi
