#pragma once
// Corruptions of a ground-truth code map that imitate a network's errors: bit flips, more on the fine bits than on
// the coarse ones (as ZebraPose's own outputs show), and a mask that shrinks at the silhouette.

#include <opencv2/core.hpp>

#include <random>
#include <vector>

namespace pushflow::render_codes {

// Per-level flip probabilities rising linearly from `first` (level 1, the most significant bit) to `last`
// (level `levels`, the finest bit).
std::vector<double> flip_probability_ramp(int levels, double first, double last);

// Flips bit channel l (channels[1 + l]) of every cell inside the mask (channels[0] > 0.5) with probability
// flip_probability[l]. Channels are 0 / 1 floats (surface_codes/code_map.h).
void flip_code_bits(const std::vector<double>& flip_probability, std::mt19937_64* rng, std::vector<cv::Mat>* channels);

// Erodes the mask channel by `radius_cells` cells (a square structuring element); radius 0 leaves it alone.
void erode_mask(int radius_cells, cv::Mat* mask);

}  // namespace pushflow::render_codes
