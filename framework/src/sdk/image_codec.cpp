// ImageFrame <-> msg::Image and RoiFrame <-> msg::RoiFrame bytes, for recording and replay.
#include <pushflow/image.h>

#include <cstdint>
#include <cstring>

namespace pushflow {
namespace {

void image_to_msg(const ImageFrame& v, msg::Image* m) {
  m->set_width(static_cast<uint32_t>(v.pixels.cols));
  m->set_height(static_cast<uint32_t>(v.pixels.rows));
  m->set_cv_type(v.pixels.type());
  const cv::Mat contiguous = v.pixels.isContinuous() ? v.pixels : v.pixels.clone();
  m->set_data(contiguous.data, contiguous.total() * contiguous.elemSize());
  *m->mutable_camera() = v.camera;
}

bool image_from_msg(const msg::Image& m, ImageFrame* v) {
  const int rows = static_cast<int>(m.height()), cols = static_cast<int>(m.width());
  const int type = m.cv_type();
  if (rows < 0 || cols < 0 || type < 0 || type != CV_MAT_TYPE(type) || CV_MAT_DEPTH(type) > CV_16F) return false;
  // The size the header claims must be the size of the data before anything is allocated: a few corrupt bytes must
  // not ask for gigabytes.
  const uint64_t pixels_claimed = static_cast<uint64_t>(rows) * static_cast<uint64_t>(cols);  // < 2^62
  const uint64_t pixel_bytes = static_cast<uint64_t>(CV_ELEM_SIZE(type));
  if (pixels_claimed > m.data().size() / pixel_bytes || pixels_claimed * pixel_bytes != m.data().size()) return false;
  cv::Mat pixels(rows, cols, type);
  if (!m.data().empty()) std::memcpy(pixels.data, m.data().data(), m.data().size());
  v->pixels = pixels;
  v->camera = m.camera();
  return true;
}

}  // namespace

bool PortTraits<ImageFrame>::encode(const ImageFrame& v, std::string* bytes) {
  msg::Image m;
  image_to_msg(v, &m);
  return m.SerializeToString(bytes);
}

bool PortTraits<ImageFrame>::decode(const std::string& bytes, ImageFrame* v) {
  msg::Image m;
  return m.ParseFromString(bytes) && image_from_msg(m, v);
}

bool PortTraits<RoiFrame>::encode(const RoiFrame& v, std::string* bytes) {
  msg::RoiFrame m;
  *m.mutable_roi() = v.geometry;
  image_to_msg(v.crop, m.mutable_crop());
  return m.SerializeToString(bytes);
}

bool PortTraits<RoiFrame>::decode(const std::string& bytes, RoiFrame* v) {
  msg::RoiFrame m;
  if (!m.ParseFromString(bytes) || !image_from_msg(m.crop(), &v->crop)) return false;
  v->geometry = m.roi();
  return true;
}

}  // namespace pushflow
