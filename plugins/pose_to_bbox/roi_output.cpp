#include "roi_output.h"

#include "roi_crop.h"

namespace pushflow::pose_to_bbox {

surface_codes::RoiGeometry emit_roi(ProcessContext& ctx, const RoiPorts& ports, const ImageFrame& frame,
                                    const ImageBox& box, const RoiOptions& options, const std::string& status) {
  const surface_codes::RoiGeometry geometry = square_and_pad(box, options.pad_ratio, options.size);
  ImageFrame roi_image;
  roi_image.pixels = crop_roi(frame.pixels, geometry, options.pad_value);
  roi_image.camera = frame.camera;
  ctx.emit(ports.roi_image, std::move(roi_image));

  msg::Roi roi;
  geometry.to_msg(&roi);
  roi.set_status(status);
  ctx.emit(ports.roi, std::move(roi));
  return geometry;
}

void emit_no_roi(ProcessContext& ctx, const RoiPorts& ports, int size, const std::string& status) {
  msg::Roi roi;
  roi.set_size(static_cast<uint32_t>(size));
  roi.set_valid(false);
  roi.set_status(status);
  ctx.emit(ports.roi, std::move(roi));
}

}  // namespace pushflow::pose_to_bbox
