#include "camera/pinhole_camera.h"

#include <cmath>

namespace pushflow::camera {

Status camera_from_msg(const msg::CameraInfo& info, PinholeCamera* camera) {
  PF_CHECK(std::isfinite(info.fx()) && std::isfinite(info.fy()) && info.fx() > 0 && info.fy() > 0)
      << "camera info has no focal length (fx " << info.fx() << ", fy " << info.fy() << ")";
  PF_CHECK(std::isfinite(info.cx()) && std::isfinite(info.cy())) << "camera info has a non-finite principal point";
  camera->fx = info.fx();
  camera->fy = info.fy();
  camera->cx = info.cx();
  camera->cy = info.cy();
  camera->width = static_cast<int>(info.width());
  camera->height = static_cast<int>(info.height());
  return Status::Ok();
}

}  // namespace pushflow::camera
