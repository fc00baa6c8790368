#pragma once
// Cropping a RoI out of an image and resizing it, in one bilinear warp.

#include "surface_codes/roi_geometry.h"

#include <opencv2/core.hpp>

namespace pushflow::pose_to_bbox {

// The size x size RoI image: each RoI pixel samples the image bilinearly at RoiGeometry::to_image of its centre, so
// crop and resize are one cv::warpAffine. Parts of the RoI outside the image take `pad_value` (every channel).
cv::Mat crop_roi(const cv::Mat& image, const surface_codes::RoiGeometry& roi, double pad_value);

}  // namespace pushflow::pose_to_bbox
