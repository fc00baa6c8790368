#pragma once
// The code map: what a ZebraPose-style network puts out over a RoI, and what a ground-truth renderer produces.
//
// Layout: 1 + L single-channel CV_32F maps of equal size (map_size x map_size; 128 x 128 for a 256 x 256 RoI),
// channel 0 the object mask, channels 1..L the code bits, most significant (coarsest) first. A value above its
// threshold reads as 1, so the maps can be probabilities (threshold 0.5) or logits (threshold 0).
// Cell (col, row) of the map lies at RoiGeometry::map_cell_centre_in_image(col, row, map_size).

#include <pushflow/status.h>

#include <opencv2/core.hpp>

#include <vector>

namespace pushflow::surface_codes {

// Sentinel of a class map cell that shows no object.
inline constexpr int kNoClass = -1;

// Channels (0 / 1 floats) of an integer class map (CV_32SC1, kNoClass where the object is not seen).
std::vector<cv::Mat> class_map_to_channels(const cv::Mat& class_map, int levels);

// Views (no copy) of the channels of a CV_32F network output blob shaped 1 x C x H x W or C x H x W (what
// cv::dnn::Net::forward returns). The views share the blob's memory, so the blob must outlive them.
pushflow::Status split_blob_channels(const cv::Mat& blob, std::vector<cv::Mat>* channels);

}  // namespace pushflow::surface_codes
