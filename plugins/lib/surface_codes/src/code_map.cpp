#include "surface_codes/code_map.h"

namespace pushflow::surface_codes {

std::vector<cv::Mat> class_map_to_channels(const cv::Mat& class_map, int levels) {
  std::vector<cv::Mat> channels;
  for (int c = 0; c <= levels; ++c) channels.push_back(cv::Mat::zeros(class_map.size(), CV_32FC1));
  for (int row = 0; row < class_map.rows; ++row) {
    const int* classes = class_map.ptr<int>(row);
    for (int col = 0; col < class_map.cols; ++col) {
      if (classes[col] == kNoClass) continue;
      channels[0].at<float>(row, col) = 1.0f;
      for (int level = 0; level < levels; ++level) {
        const int bit = (classes[col] >> (levels - 1 - level)) & 1;
        channels[level + 1].at<float>(row, col) = static_cast<float>(bit);
      }
    }
  }
  return channels;
}

pushflow::Status split_blob_channels(const cv::Mat& blob, std::vector<cv::Mat>* channels) {
  PF_CHECK(blob.type() == CV_32F || blob.depth() == CV_32F) << "code map blob must be CV_32F";
  PF_CHECK(blob.dims == 4 || blob.dims == 3) << "code map blob must be 1 x C x H x W or C x H x W, has "
                                             << blob.dims << " dimensions";
  const int first = blob.dims - 3;
  PF_CHECK(blob.dims == 3 || blob.size[0] == 1) << "code map blob holds " << blob.size[0] << " images, expected 1";
  PF_CHECK(blob.isContinuous()) << "code map blob must be continuous";
  const int num_channels = blob.size[first], height = blob.size[first + 1], width = blob.size[first + 2];
  channels->clear();
  float* data = const_cast<float*>(blob.ptr<float>());  // cv::Mat headers are non-const; the views are only read
  for (int c = 0; c < num_channels; ++c) {
    channels->emplace_back(height, width, CV_32FC1, data + static_cast<size_t>(c) * height * width);
  }
  return pushflow::Status::Ok();
}

}  // namespace pushflow::surface_codes
