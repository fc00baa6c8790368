#include "ros_messages/ros_messages.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>
#include <sstream>

namespace pushflow::ros_messages {
namespace {

struct Encoding {
  const char* name;
  int ros_type;      // the pixel layout in the ROS message
  int project_type;  // the cv::Mat the project holds
  int to_rgb;        // cvtColor code from the ROS layout to the project's, -1 when the bytes are the same
  int from_rgb;      // and back
};

// The order of supported_encodings().
constexpr Encoding kEncodings[] = {
    {"rgb8", CV_8UC3, CV_8UC3, -1, -1},
    {"bgr8", CV_8UC3, CV_8UC3, cv::COLOR_BGR2RGB, cv::COLOR_RGB2BGR},
    {"bgra8", CV_8UC4, CV_8UC3, cv::COLOR_BGRA2RGB, cv::COLOR_RGB2BGRA},
    {"mono8", CV_8UC1, CV_8UC1, -1, -1},
    {"16UC1", CV_16UC1, CV_16UC1, -1, -1},
    {"32FC1", CV_32FC1, CV_32FC1, -1, -1},
};

const Encoding* find_encoding(const std::string& name) {
  for (const Encoding& e : kEncodings)
    if (name == e.name) return &e;
  return nullptr;
}

std::string encoding_list() {
  std::string list;
  for (const Encoding& e : kEncodings) list += (list.empty() ? "" : ", ") + std::string(e.name);
  return list;
}

std::string type_name(int type) {
  switch (type) {
    case CV_8UC1: return "CV_8UC1";
    case CV_8UC3: return "CV_8UC3";
    case CV_8UC4: return "CV_8UC4";
    case CV_16UC1: return "CV_16UC1";
    case CV_32FC1: return "CV_32FC1";
    default: {
      std::ostringstream s;
      s << "cv type " << type;
      return s.str();
    }
  }
}

void swap_bytes(cv::Mat* m) {
  const size_t elem = m->elemSize1();
  for (int r = 0; r < m->rows; ++r) {
    uint8_t* row = m->ptr<uint8_t>(r);
    const size_t n = static_cast<size_t>(m->cols) * m->channels();
    for (size_t i = 0; i < n; ++i) std::reverse(row + i * elem, row + (i + 1) * elem);
  }
}

}  // namespace

const std::vector<std::string>& supported_encodings() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Encoding& e : kEncodings) v.push_back(e.name);
    return v;
  }();
  return names;
}

std::string default_encoding(const cv::Mat& pixels) {
  switch (pixels.type()) {
    case CV_8UC3: return "rgb8";
    case CV_8UC1: return "mono8";
    case CV_16UC1: return "16UC1";
    case CV_32FC1: return "32FC1";
    default: return "";
  }
}

Status to_ros_image(const ImageFrame& frame, const msg::Header& header, const std::string& encoding,
                    sensor_msgs::Image* out) {
  const cv::Mat& pixels = frame.pixels;
  PF_CHECK(!pixels.empty()) << "image is empty";
  const std::string name = encoding.empty() ? default_encoding(pixels) : encoding;
  PF_CHECK(!name.empty()) << "image pixels are " << type_name(pixels.type()) << ", which no ROS encoding here holds ("
                          << encoding_list() << ")";
  const Encoding* e = find_encoding(name);
  PF_CHECK(e) << "unknown image encoding '" << name << "' (supported: " << encoding_list() << ")";
  PF_CHECK(pixels.type() == e->project_type)
      << "image encoding " << name << " needs " << type_name(e->project_type) << " pixels, the image is "
      << type_name(pixels.type());
  PF_RETURN_IF_ERROR(to_ros_header(header, &out->header));
  cv::Mat ros_pixels;
  if (e->from_rgb >= 0) {
    cv::cvtColor(pixels, ros_pixels, e->from_rgb);
  } else {
    ros_pixels = pixels;
  }
  out->height = static_cast<uint32_t>(ros_pixels.rows);
  out->width = static_cast<uint32_t>(ros_pixels.cols);
  out->encoding = name;
  out->is_bigendian = 0;
  const size_t row_bytes = static_cast<size_t>(ros_pixels.cols) * ros_pixels.elemSize();
  out->step = static_cast<uint32_t>(row_bytes);
  out->data.resize(row_bytes * static_cast<size_t>(ros_pixels.rows));
  for (int r = 0; r < ros_pixels.rows; ++r)
    std::memcpy(out->data.data() + static_cast<size_t>(r) * row_bytes, ros_pixels.ptr(r), row_bytes);
  return Status::Ok();
}

Status from_ros_image(const sensor_msgs::Image& image, const std::string& what, ImageFrame* frame) {
  const Encoding* e = find_encoding(image.encoding);
  PF_CHECK(e) << what << ": unknown image encoding '" << image.encoding << "' (supported: " << encoding_list()
              << ")";
  PF_CHECK(image.width > 0 && image.height > 0)
      << what << ": image is empty (" << image.width << " x " << image.height << ")";
  const size_t pixel_bytes = CV_ELEM_SIZE(e->ros_type);
  const size_t row_bytes = static_cast<size_t>(image.width) * pixel_bytes;
  PF_CHECK(image.step >= row_bytes) << what << ": step " << image.step << " bytes is shorter than a row of "
                                    << image.width << " " << image.encoding << " pixels (" << row_bytes << " bytes)";
  const size_t needed = static_cast<size_t>(image.step) * (image.height - 1) + row_bytes;
  PF_CHECK(image.data.size() >= needed) << what << ": " << image.width << " x " << image.height << " "
                                        << image.encoding << " with step " << image.step << " needs " << needed
                                        << " bytes of data, the message has " << image.data.size();
  // A view of the message's bytes; the copy below owns them.
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), e->ros_type,
                     const_cast<uint8_t*>(image.data.data()), image.step);
  if (e->to_rgb >= 0) {
    cv::cvtColor(view, frame->pixels, e->to_rgb);
  } else {
    frame->pixels = view.clone();
  }
  if (image.is_bigendian && pixel_bytes > 1 && e->to_rgb < 0) swap_bytes(&frame->pixels);
  return Status::Ok();
}

Status depth_in_metres(const cv::Mat& depth, const std::string& what, cv::Mat* metres) {
  if (depth.type() == CV_32FC1) {
    *metres = depth.clone();
    return Status::Ok();
  }
  PF_CHECK(depth.type() == CV_16UC1) << what << ": depth must be 16UC1 (millimetres) or 32FC1 (metres), it is "
                                     << type_name(depth.type());
  depth.convertTo(*metres, CV_32FC1, 1e-3);
  return Status::Ok();
}

}  // namespace pushflow::ros_messages
