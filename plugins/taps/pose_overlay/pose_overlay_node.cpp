#include "pose_overlay_node.h"

#include "overlay_drawing.h"

#include "camera/pinhole_camera.h"
#include "roi/roi_geometry.h"
#include "object_model/triangle_mesh.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>
#include <vector>

namespace pushflow::pose_overlay {

PoseOverlayNode::PoseOverlayNode() {
  image_ = declare_input<ImageFrame>("image", "the full camera frame (RGB8) with K and T_W_C; drives");
  estimate_ = declare_input<msg::Pose>(
      "estimate_camera",
      "T_C_O estimated for the frame (pnp.object_pose_camera); used only at the frame's stamp (wired EXACT: only "
      "frames with a pose are drawn)",
      InputWiring::latest_before().optional());
  pnp_status_ = declare_input<msg::Scalar>(
      "pnp_status", "pnp.status (one per answered frame, 0 = no pose); frames without a pose are drawn too",
      InputWiring::exact().optional());
  roi_ = declare_input<RoiFrame>("roi", "the frame's RoI (pose_to_bbox.roi)", InputWiring::latest_before().optional());
  truth_ = declare_input<msg::Pose>("truth", "ground-truth T_W_O, drawn through the frame's T_W_C",
                                    InputWiring::latest_before().interpolated().optional());

  bind_param("out_dir", &options_.out_dir, "folder for overlay_NNNN.png");
  bind_param("save_every_n", &options_.save_every_n, "draw and save one frame in n; 0 = none", {0, 100000});
  bind_param("max_frames", &options_.max_frames, "overlays written at most; 0 = unlimited", {0, 1e9});
  bind_param("model", &options_.model,
             "object model PLY whose bounding box is drawn: a path or a shared asset name (pushflow/assets.h)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit,
             "metres per model unit (BOP models are in millimetres)", {1e-6, 1e3});
  bind_param("inset_px", &options_.inset_px, "side of the RoI inset at the top-right corner, px; 0 = none",
             {0, 4096});
}

Status PoseOverlayNode::open(Context&) {
  object_model::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(object_model::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh));
  corners_O_ = mesh.bounding_box_corners_m();
  axis_length_m_ = 0.5 * (mesh.max_corner_m() - mesh.min_corner_m()).minCoeff();

  const std::string& dir = options_.out_dir;
  if (options_.save_every_n > 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    PF_CHECK(!ec) << "parameter 'out_dir': cannot create " << dir << ": " << ec.message();
    PF_CHECK(std::filesystem::is_directory(dir, ec)) << "parameter 'out_dir': " << dir << " is not a folder";
  }
  return Status::Ok();
}

Status PoseOverlayNode::process(ProcessContext& ctx) {
  const int64_t frame = frames_++, every_n = options_.save_every_n, max_frames = options_.max_frames;
  if (every_n == 0 || frame % every_n != 0 || (max_frames > 0 && written_ >= max_frames)) return Status::Ok();
  const ImageFrame& image = *ctx.input(image_);
  PF_CHECK(!image.pixels.empty() && image.pixels.type() == CV_8UC3)
      << "input 'image': expected an RGB8 (CV_8UC3) frame, got " << image.pixels.cols << "x" << image.pixels.rows
      << " of type " << image.pixels.type();
  camera::PinholeCamera camera;
  PF_RETURN_IF_ERROR(camera::camera_from_msg(image.camera, &camera).prepend("camera of the frame: "));

  // Results of other frames (a sampled input's held packet) are not this frame's.
  const auto at_frame = [&](auto port) { return ctx.input_stamp_ns(port) == ctx.stamp_ns() ? ctx.input(port) : nullptr; };
  std::optional<Eigen::Isometry3d> T_C_O_est, T_C_O_truth;
  if (const msg::Pose* estimate = at_frame(estimate_)) {
    Eigen::Isometry3d T;
    PF_RETURN_IF_ERROR(pose_from_msg(*estimate, "estimate_camera", &T));
    T_C_O_est = T;
  }
  std::optional<roi::RoiGeometry> roi;
  if (const RoiFrame* r = at_frame(roi_); r && r->geometry.valid()) {
    roi::RoiGeometry g;
    PF_RETURN_IF_ERROR(roi::RoiGeometry::from_msg(r->geometry, &g).prepend("input 'roi': "));
    roi = g;
  }
  if (const msg::Pose* truth = ctx.input(truth_)) {
    if (image.camera.has_t_w_c()) {
      Eigen::Isometry3d T_W_O, T_W_C;
      PF_RETURN_IF_ERROR(pose_from_msg(*truth, "truth", &T_W_O));
      PF_RETURN_IF_ERROR(camera_pose_from_msg(image.camera, &T_W_C));
      T_C_O_truth = T_W_C.inverse() * T_W_O;
    } else if (!warned_truth_without_camera_pose_) {
      warned_truth_without_camera_pose_ = true;
      ctx.log().warn("truth is wired but the frames carry no camera pose T_W_C: the truth is not drawn");
    }
  }

  cv::Mat bgr;
  cv::cvtColor(image.pixels, bgr, cv::COLOR_RGB2BGR);
  const int inset_px = options_.inset_px;
  cv::Mat inset;
  if (roi && inset_px > 0) inset = crop_square(bgr, *roi, inset_px);  // before anything is drawn over it

  auto corners_C = [&](const Eigen::Isometry3d& T_C_O) {
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; ++k) c[k] = T_C_O * corners_O_[k];
    return c;
  };
  if (T_C_O_truth) draw_box_wireframe(bgr, corners_C(*T_C_O_truth), camera, kTruthColour, 1);
  if (roi) draw_roi_square(bgr, *roi, kRoiColour, 2);
  if (T_C_O_est) {
    draw_box_wireframe(bgr, corners_C(*T_C_O_est), camera, kEstimateColour, 2);
    draw_axes(bgr, *T_C_O_est, axis_length_m_, camera, 2);
  }
  if (!inset.empty()) paste_inset(bgr, inset, kRoiColour, "RoI crop");

  std::vector<LegendEntry> legend = {{"RoI", {kRoiColour}}, {"estimate (PnP)", {kEstimateColour}}};
  if (T_C_O_truth) legend.push_back({"ground truth", {kTruthColour}});
  legend.push_back({"axes x y z", {kAxisColours[0], kAxisColours[1], kAxisColours[2]}});
  draw_legend(bgr, legend);

  std::ostringstream caption;
  caption << std::fixed << std::setprecision(3) << "t = " << static_cast<double>(ctx.stamp_ns()) * 1e-9 << " s";
  if (T_C_O_est && T_C_O_truth) {
    const double dt_mm = 1000.0 * (T_C_O_est->translation() - T_C_O_truth->translation()).norm();
    const double dr_deg =
        Eigen::AngleAxisd(T_C_O_est->linear().transpose() * T_C_O_truth->linear()).angle() * 180.0 / M_PI;
    caption << std::setprecision(1) << "   estimate - truth: " << dt_mm << " mm, " << dr_deg << " deg";
  } else if (!T_C_O_est) {
    caption << "   no pose";
  }
  if (const msg::Scalar* status = at_frame(pnp_status_); status && status->value() > 0) {
    caption << std::setprecision(0) << "   PnP inliers " << status->value();
  }
  if (!roi) caption << "   no RoI";
  draw_caption(bgr, caption.str());

  char name[32];
  std::snprintf(name, sizeof(name), "overlay_%04lld.png", static_cast<long long>(written_));
  const std::string path = (std::filesystem::path(options_.out_dir) / name).string();
  bool written = false;
  std::string why;
  try {
    written = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  PF_CHECK(written) << "cannot write " << path << why;
  ++written_;
  return Status::Ok();
}

Status PoseOverlayNode::close(Context& ctx) {
  ctx.log().info("wrote {} overlays in {} ({} frames seen)", written_, options_.out_dir, frames_);
  return Status::Ok();
}

}  // namespace pushflow::pose_overlay
