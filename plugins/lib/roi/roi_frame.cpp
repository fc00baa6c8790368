#include "roi/roi_frame.h"

#include "roi/roi_crop.h"

namespace pushflow::roi {

RoiFrame make_roi(const ImageFrame& frame, const ImageBox& box, const RoiOptions& options, const std::string& status,
                  int64_t stamp_ns) {
  const RoiGeometry geometry = square_and_pad(box, options.pad_ratio, options.size);
  RoiFrame roi;
  geometry.to_msg(&roi.geometry);
  roi.geometry.mutable_header()->set_stamp_ns(stamp_ns);
  roi.geometry.set_status(status);
  roi.crop.pixels = crop_roi(frame.pixels, geometry, options.pad_value);
  roi.crop.camera = frame.camera;
  return roi;
}

RoiFrame make_no_roi(const msg::CameraInfo& camera, int size, const std::string& status, int64_t stamp_ns) {
  RoiFrame roi;
  roi.geometry.mutable_header()->set_stamp_ns(stamp_ns);
  roi.geometry.set_size(static_cast<uint32_t>(size));
  roi.geometry.set_valid(false);
  roi.geometry.set_status(status);
  roi.crop.camera = camera;
  return roi;
}

RoiFrame no_roi_for_frame(ProcessContext& ctx, const ImageFrame& frame, int size, const std::string& status,
                          int64_t* count) {
  ++*count;
  if (*count <= 3 || *count % 100 == 0) {
    ctx.log().warn("frame at {} ns: no RoI, {} ({} such frames so far)", ctx.stamp_ns(), status, *count);
  }
  return make_no_roi(frame.camera, size, status, ctx.stamp_ns());
}

}  // namespace pushflow::roi
