#pragma once
// Decoding the detector's output blob into its one best box (contract in README.md).
//
// Output 1 x 5 x h x w float32 (h = H / 4, w = W / 4): channel 0 the centre heatmap logit; channels 1, 2 the box
// centre's offset (dx, dy) from the cell centre, in cells; channels 3, 4 the log of the box width and height in input
// pixels. Cell (col j, row i) is centred at input pixel (4 j + 1.5, 4 i + 1.5), so the box centre is at
// (4 (j + dx) + 1.5, 4 (i + dy) + 1.5) and its size (exp(c3), exp(c4)).

#include "roi/roi_projection.h"

#include <pushflow/status.h>

#include <opencv2/core.hpp>

namespace pushflow::cnn_detector {

inline constexpr int kOutputStride = 4;    // input pixels per output cell
inline constexpr int kOutputChannels = 5;  // heatmap, dx, dy, log width, log height

struct Detection {
  double score = 0;            // sigmoid of the best heatmap logit
  double logit = 0;            // the best heatmap logit
  int row = 0, col = 0;        // its cell
  roi::ImageBox box;  // in input pixels (pixel-centre coordinates)
};

// Inputs: `blob` 1 x 5 x h x w CV_32F.
// Outputs: `*detection` from the cell with the largest heatmap logit (the first in row-major order on a tie).
// Errors: the blob has another shape or type, no heatmap logit is a number, or the best cell's box is not finite.
Status decode_detection(const cv::Mat& blob, Detection* detection);

}  // namespace pushflow::cnn_detector
