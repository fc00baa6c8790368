// ImageFrame <-> msg::Image bytes, for recording and replay.
#include <pushflow/image.h>

namespace pushflow {

bool PortTraits<ImageFrame>::encode(const ImageFrame& v, std::string* bytes) {
  msg::Image m;
  m.set_width(static_cast<uint32_t>(v.pixels.cols));
  m.set_height(static_cast<uint32_t>(v.pixels.rows));
  m.set_cv_type(v.pixels.type());
  const cv::Mat contiguous = v.pixels.isContinuous() ? v.pixels : v.pixels.clone();
  m.set_data(contiguous.data, contiguous.total() * contiguous.elemSize());
  *m.mutable_camera() = v.camera;
  return m.SerializeToString(bytes);
}

bool PortTraits<ImageFrame>::decode(const std::string& bytes, ImageFrame* v) {
  msg::Image m;
  if (!m.ParseFromString(bytes)) return false;
  const int rows = static_cast<int>(m.height()), cols = static_cast<int>(m.width());
  if (rows < 0 || cols < 0 || CV_MAT_DEPTH(m.cv_type()) > CV_16F) return false;
  cv::Mat pixels(rows, cols, m.cv_type());
  if (m.data().size() != pixels.total() * pixels.elemSize()) return false;
  std::memcpy(pixels.data, m.data().data(), m.data().size());
  v->pixels = pixels;
  v->camera = m.camera();
  return true;
}

}  // namespace pushflow
