#include "roi_crop.h"

#include <opencv2/imgproc.hpp>

namespace pushflow::pose_to_bbox {

cv::Mat crop_roi(const cv::Mat& image, const surface_codes::RoiGeometry& roi, double pad_value) {
  // With WARP_INVERSE_MAP the matrix maps destination (RoI) pixels to source (image) pixels, both in OpenCV's
  // pixel-centre coordinates: exactly image = (x0, y0) + roi * scale.
  const cv::Matx23d roi_to_image(roi.scale, 0.0, roi.x0, 0.0, roi.scale, roi.y0);
  cv::Mat out;
  cv::warpAffine(image, out, roi_to_image, cv::Size(roi.size, roi.size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar::all(pad_value));
  return out;
}

}  // namespace pushflow::pose_to_bbox
