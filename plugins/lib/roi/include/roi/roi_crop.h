#pragma once
// Cropping a RoI out of an image and resizing it to size x size, in one bilinear pass.
//
// Every RoI pixel (col j, row i) samples the image bilinearly at RoiGeometry::to_image((j, i)) (pixel-centre
// coordinates, any sub-pixel offset and scale); image pixels outside the frame count as `pad_value` (every
// channel), so the frame's edge blends into the pad as with cv::BORDER_CONSTANT.

#include "roi/roi_geometry.h"

#include <opencv2/core.hpp>

namespace pushflow::roi {

// The size x size RoI image, of the image's type. 8-bit images (any channel count) take a separable fixed-point
// resampler (each needed image row resampled along x once, then two such rows blended per RoI row; AVX-512 VBMI
// steps where the build targets it, the same arithmetic in plain C++ otherwise): sample positions quantised to 1/64
// pixel, values rounded to 8 bits. About 0.03-0.04 ms for a 256 x 256 RGB RoI of a 640 x 360 frame on one thread,
// 6-10x faster than the warp (roi_crop_benchmark). Other depths, and geometries beyond 1e6 pixels, take
// crop_roi_warp.
cv::Mat crop_roi(const cv::Mat& image, const RoiGeometry& roi, double pad_value);

// The same in one cv::warpAffine (INTER_LINEAR, BORDER_CONSTANT), which quantises sample positions to 1/32 pixel:
// the general path, and the benchmark's baseline.
cv::Mat crop_roi_warp(const cv::Mat& image, const RoiGeometry& roi, double pad_value);

}  // namespace pushflow::roi
