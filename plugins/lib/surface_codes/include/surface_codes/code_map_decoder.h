#pragma once
// Code map -> 2D-3D correspondences: every mask cell whose code names a non-empty class gives one pair, the cell's
// centre in original-image pixels and its class's 3D point in the object frame.

#include "surface_codes/code_book.h"
#include "roi/roi_geometry.h"

#include <pushflow/messages.pb.h>
#include <pushflow/status.h>

#include <opencv2/core.hpp>

#include <vector>

namespace pushflow::surface_codes {

using roi::RoiGeometry;

struct CodeMapDecodeOptions {
  float mask_threshold = 0.5f;  // mask values above it are object cells
  float bit_threshold = 0.5f;   // bit values above it are 1
};

struct CodeMapDecodeStats {
  int mask_cells = 0;        // cells the mask marks as object
  int empty_class_cells = 0;  // of those, cells whose class has no point (skipped)
  int pairs = 0;             // correspondences produced
};

// Inputs: `channels` as in code_map.h, with 1 + book.levels() maps of one square size; `roi` the geometry the map
// was computed over; `book` the dictionary of the codes the network was trained on.
// Outputs: `out->pair` is replaced by the pairs in row-major cell order (u, v in image pixels, pixel-centre
// convention; x, y, z in metres, object frame) and `out->cell_px` by the image pixels one cell spans
// (roi.scale * roi.size / map side); the header is left alone. `stats` may be null.
// Errors: channel count, sizes or types that do not fit.
pushflow::Status decode_code_map(const std::vector<cv::Mat>& channels, const RoiGeometry& roi, const CodeBook& book,
                                 const CodeMapDecodeOptions& options, pushflow::msg::Correspondences* out,
                                 CodeMapDecodeStats* stats = nullptr);

}  // namespace pushflow::surface_codes
