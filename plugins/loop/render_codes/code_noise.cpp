#include "code_noise.h"

#include <opencv2/imgproc.hpp>

namespace pushflow::render_codes {

std::vector<double> flip_probability_ramp(int levels, double first, double last) {
  std::vector<double> p(levels, first);
  for (int l = 1; l < levels; ++l) p[l] = first + (last - first) * l / (levels - 1);
  return p;
}

void flip_code_bits(const std::vector<double>& flip_probability, std::mt19937_64* rng, std::vector<cv::Mat>* channels) {
  const cv::Mat& mask = (*channels)[0];
  // Written out rather than std::uniform_real_distribution, whose output differs between standard libraries.
  auto uniform01 = [rng]() { return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0); };
  for (size_t level = 0; level < flip_probability.size(); ++level) {
    const double p = flip_probability[level];
    if (p <= 0) continue;
    cv::Mat& bits = (*channels)[level + 1];
    for (int row = 0; row < bits.rows; ++row) {
      const float* inside = mask.ptr<float>(row);
      float* bit = bits.ptr<float>(row);
      for (int col = 0; col < bits.cols; ++col) {
        if (inside[col] > 0.5f && uniform01() < p) bit[col] = 1.0f - bit[col];
      }
    }
  }
}

void erode_mask(int radius_cells, cv::Mat* mask) {
  if (radius_cells <= 0) return;
  const int side = 2 * radius_cells + 1;
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side));
  // Cells outside the map count as background, so the silhouette erodes at the map's border too.
  cv::erode(*mask, *mask, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
}

}  // namespace pushflow::render_codes
