#include "detection_decoder.h"

#include <cmath>
#include <limits>

namespace pushflow::cnn_detector {

Status decode_detection(const cv::Mat& blob, Detection* detection) {
  PF_CHECK(blob.dims == 4 && blob.depth() == CV_32F && blob.size[0] == 1 && blob.size[1] == kOutputChannels &&
           blob.isContinuous())
      << "the detector's output must be a continuous 1 x 5 x h x w float32 blob";
  const int h = blob.size[2], w = blob.size[3];
  const float* heat = blob.ptr<float>();
  const auto channel = [&](int c, int i) { return heat[static_cast<size_t>(c) * h * w + i]; };

  int best = -1;
  float best_logit = -std::numeric_limits<float>::infinity();
  for (int i = 0; i < h * w; ++i) {
    if (heat[i] > best_logit) {  // NaN never wins
      best_logit = heat[i];
      best = i;
    }
  }
  PF_CHECK(best >= 0) << "the detector's heatmap holds no logit above -inf (NaN or -inf everywhere)";
  const int row = best / w, col = best % w;
  const double centre_u = kOutputStride * (col + channel(1, best)) + 1.5;
  const double centre_v = kOutputStride * (row + channel(2, best)) + 1.5;
  const double width = std::exp(static_cast<double>(channel(3, best)));
  const double height = std::exp(static_cast<double>(channel(4, best)));
  PF_CHECK(std::isfinite(centre_u) && std::isfinite(centre_v) && std::isfinite(width) && std::isfinite(height))
      << "the detector's box at cell (row " << row << ", col " << col << ") is not finite";

  detection->logit = best_logit;
  detection->score = 1.0 / (1.0 + std::exp(-static_cast<double>(best_logit)));
  detection->row = row;
  detection->col = col;
  detection->box = {centre_u - 0.5 * width, centre_v - 0.5 * height, centre_u + 0.5 * width,
                    centre_v + 0.5 * height};
  return Status::Ok();
}

}  // namespace pushflow::cnn_detector
