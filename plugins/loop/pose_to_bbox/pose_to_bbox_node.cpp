#include "pose_to_bbox_node.h"

#include "camera/pinhole_camera.h"
#include "object_model/triangle_mesh.h"
#include "roi/roi_projection.h"

#include <spdlog/spdlog.h>

namespace pushflow::pose_to_bbox {
namespace {

const char* const kReasonNames[] = {"no prediction", "no camera pose", "bad input", "behind the camera",
                                    "outside the image"};

}  // namespace

PoseToBboxNode::PoseToBboxNode() {
  prediction_ = declare_input<msg::Pose>("prediction", "T_W_O predicted for the frame (absent until the first)",
                                         InputWiring::latest_before().optional());
  image_ = declare_input<ImageFrame>("image", "camera frame with K, T_R_C and T_W_C; drives the node");
  detection_ = declare_input<RoiFrame>(
      "detection", "a full-frame detector's RoI for the same frame; a valid one is the frame's RoI instead",
      InputWiring::exact().optional());
  roi_ = declare_output<RoiFrame>("roi", "the RoI: geometry (image = (x0, y0) + roi * scale, pixel centres), the "
                                         "size x size crop around the predicted object and the frame's camera; or "
                                         "valid = false with the reason");
  prediction_camera_ = declare_output<msg::Pose>("prediction_camera", "T_C_O predicted, at the frame time");

  bind_param("model", &options_.model,
             "object model PLY whose bounding box is projected: a path or a shared asset name (pushflow/assets.h)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit,
             "metres per model unit (BOP models are in millimetres)", {1e-6, 1e3});
  bind_param("pad_ratio", &options_.roi.pad_ratio, "side of the RoI over the larger side of the 2D box", {1.0, 10.0});
  bind_param("size", &options_.roi.size, "RoI image side, pixels (the pose network's input size)", {8, 4096});
  bind_param("pad_value", &options_.roi.pad_value, "value of RoI pixels outside the image", {0.0, 65535.0});
  bind_param("carry_prediction", &options_.carry_prediction,
             "carry the prediction from its stamp to the frame's time on the robot's motion (the box riding on the "
             "bumper), from the frames' own cameras");
  bind_param("near_plane_m", &options_.near_plane_m, "box parts nearer to the camera than this are cut",
             {1e-4, 10.0});
}

Status PoseToBboxNode::open(Context& ctx) {
  std::string path;
  object_model::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(
      object_model::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh, &path));
  corners_O_ = mesh.bounding_box_corners_m();
  robot_motion_.clear();
  const Eigen::Vector3d extent = mesh.max_corner_m() - mesh.min_corner_m();
  ctx.log().info("object bounding box {:.3f} x {:.3f} x {:.3f} m from {}", extent.x(), extent.y(), extent.z(), path);
  return Status::Ok();
}

void PoseToBboxNode::emit_invalid(ProcessContext& ctx, const ImageFrame& image, Reason reason,
                                  const std::string& status) {
  ctx.emit(roi_, roi::no_roi_for_frame(ctx, image, options_.roi.size, status, &invalid_[reason]));
}

Status PoseToBboxNode::process(ProcessContext& ctx) {
  ++frames_;
  const ImageFrame& image = *ctx.input(image_);
  if (options_.carry_prediction) robot_motion_.add_frame(ctx.stamp_ns(), image.camera);
  if (const RoiFrame* detection = ctx.input(detection_); detection && detection->geometry.valid()) {
    ++from_detection_;
    ctx.emit(roi_, *detection);
    return Status::Ok();
  }
  const msg::Pose* prediction = ctx.input(prediction_);
  if (!prediction) {
    emit_invalid(ctx, image, kNoPrediction, "no prediction for this frame");
    return Status::Ok();
  }
  if (!image.camera.has_t_w_c()) {
    emit_invalid(ctx, image, kNoCameraPose,
                 "the frame has no camera pose T_W_C (stamp it at the source or with the camera_pose plugin)");
    return Status::Ok();
  }

  // Malformed data is the producer's error: report it as an error status as well as an invalid RoI.
  Eigen::Isometry3d T_W_O, T_W_C;
  camera::PinholeCamera camera;
  Status status = pose_from_msg(*prediction, "prediction", &T_W_O);
  if (status.ok()) status = camera_pose_from_msg(image.camera, &T_W_C);
  if (status.ok()) status = camera::camera_from_msg(image.camera, &camera);
  if (status.ok() && image.pixels.empty()) status = Status::Error("image has no pixels");
  if (!status.ok()) {
    emit_invalid(ctx, image, kBadInput, status.message());
    return status;
  }

  // The prediction is for its own stamp, at or before the frame: carried on the robot's motion since (the box rides
  // on the bumper; roi/robot_motion.h).
  if (options_.carry_prediction) {
    T_W_O = robot_motion_.carry(T_W_O, *ctx.input_stamp_ns(prediction_), ctx.stamp_ns());
  }
  // The RoI goes out before prediction_camera, so that a consumer of the prediction that samples the RoI (e.g.
  // pose_accuracy scoring the prediction) finds the frame's RoI there.
  const Eigen::Isometry3d T_C_O = T_W_C.inverse() * T_W_O;  // eq. 3
  emit_roi(ctx, image, camera, T_C_O);
  ctx.emit(prediction_camera_, pose_to_msg(T_C_O, ctx.stamp_ns(), frames::kCamera, frames::kObject));
  return Status::Ok();
}

void PoseToBboxNode::emit_roi(ProcessContext& ctx, const ImageFrame& image, const camera::PinholeCamera& camera,
                              const Eigen::Isometry3d& T_C_O) {
  std::array<Eigen::Vector3d, 8> corners_C;
  for (int k = 0; k < 8; ++k) corners_C[k] = T_C_O * corners_O_[k];  // eqs. 4-5
  const roi::ProjectedBox projected = roi::project_box(corners_C, camera, options_.near_plane_m);  // eqs. 6-7
  if (projected.visibility == roi::Visibility::kBehindCamera) {
    emit_invalid(ctx, image, kBehindCamera, "predicted object is behind the camera");
  } else if (!roi::overlaps_image(projected.box, image.pixels.cols, image.pixels.rows)) {
    emit_invalid(ctx, image, kOutsideImage, "predicted object is outside the image");
  } else {
    const bool cut = projected.visibility == roi::Visibility::kClippedAtNearPlane;
    clipped_ += cut;
    ctx.emit(roi_, roi::make_roi(image, projected.box, options_.roi, cut ? "ok, box cut at the near plane" : "ok",
                                 ctx.stamp_ns()));
  }
}

Status PoseToBboxNode::close(Context& ctx) {
  int64_t invalid = 0;
  for (int64_t n : invalid_) invalid += n;
  ctx.record_metric("rois_from_detection", static_cast<double>(from_detection_));
  ctx.log().info("{} frames, {} RoIs ({} cut at the near plane, {} from the detector), {} without: {} {}, {} {}, "
                 "{} {}, {} {}, {} {}",
                 frames_, frames_ - invalid, clipped_, from_detection_, invalid, invalid_[0], kReasonNames[0], invalid_[1],
                 kReasonNames[1], invalid_[2], kReasonNames[2], invalid_[3], kReasonNames[3], invalid_[4],
                 kReasonNames[4]);
  return Status::Ok();
}

}  // namespace pushflow::pose_to_bbox
