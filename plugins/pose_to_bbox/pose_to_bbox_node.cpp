#include "pose_to_bbox_node.h"

#include "roi_projection.h"

#include "surface_codes/message_geometry.h"
#include "surface_codes/triangle_mesh.h"

#include <spdlog/spdlog.h>

namespace pushflow::pose_to_bbox {
namespace {

const char* const kReasonNames[] = {"no prediction", "no robot pose", "bad input", "behind the camera",
                                    "outside the image"};

}  // namespace

PoseToBboxNode::PoseToBboxNode() {
  prediction_ = declare_input<msg::Pose>("prediction", "T_W_O predicted for the frame", InputWiring::latest_before());
  image_ = declare_input<ImageFrame>("image", "camera frame with K and T_R_C; drives the node");
  robot_pose_ = declare_input<msg::Pose>("robot_pose", "T_W_R at the frame time",
                                         InputWiring::latest_before().interpolated());
  roi_image_ = declare_output<ImageFrame>("roi_image", "size x size crop around the predicted object; valid RoIs only");
  roi_ = declare_output<msg::Roi>("roi", "RoI geometry: image = (x0, y0) + roi * scale (pixel centres); valid flag");
  prediction_camera_ = declare_output<msg::Pose>("prediction_camera", "T_C_O predicted, at the frame time");

  bind_param("model", &options_.model,
             "object model PLY whose bounding box is projected: a path or a shared asset name (pushflow/assets.h)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit,
             "metres per model unit (BOP models are in millimetres)", {1e-6, 1e3});
  bind_param("pad_ratio", &options_.roi.pad_ratio, "side of the RoI over the larger side of the 2D box", {1.0, 10.0});
  bind_param("size", &options_.roi.size, "RoI image side, pixels (the pose network's input size)", {8, 4096});
  bind_param("pad_value", &options_.roi.pad_value, "value of RoI pixels outside the image", {0.0, 65535.0});
  bind_param("near_plane_m", &options_.near_plane_m, "box parts nearer to the camera than this are cut",
             {1e-4, 10.0});
}

Status PoseToBboxNode::open(Context& ctx) {
  std::string path;
  surface_codes::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(
      surface_codes::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh, &path));
  corners_O_ = mesh.bounding_box_corners_m();
  const Eigen::Vector3d extent = mesh.max_corner_m() - mesh.min_corner_m();
  ctx.log().info("object bounding box {:.3f} x {:.3f} x {:.3f} m from {}", extent.x(), extent.y(), extent.z(), path);
  return Status::Ok();
}

void PoseToBboxNode::emit_invalid(ProcessContext& ctx, Reason reason, const std::string& status) {
  const int64_t count = ++invalid_[reason];
  if (count <= 3 || count % 100 == 0) {
    ctx.log().warn("frame at {} ns: no RoI, {} ({} such frames so far)", ctx.stamp_ns(), status, count);
  }
  emit_no_roi(ctx, {roi_image_, roi_}, options_.roi.size, status);
}

Status PoseToBboxNode::process(ProcessContext& ctx) {
  ++frames_;
  const ImageFrame* image = ctx.input(image_);
  const msg::Pose* prediction = ctx.input(prediction_);
  const msg::Pose* robot_pose = ctx.input(robot_pose_);
  if (!image) return Status::Error("fired without an image");
  if (!prediction) {
    emit_invalid(ctx, kNoPrediction, "no prediction for this frame");
    return Status::Ok();
  }
  if (!robot_pose) {
    emit_invalid(ctx, kNoRobotPose, "no robot pose at the frame time");
    return Status::Ok();
  }

  // Malformed data is the producer's error: report it as an error status as well as an invalid RoI.
  Eigen::Isometry3d T_W_O, T_W_R, T_R_C;
  surface_codes::PinholeCamera camera;
  Status status = pose_from_msg(*prediction, "prediction", &T_W_O);
  if (status.ok()) status = pose_from_msg(*robot_pose, "robot_pose", &T_W_R);
  if (status.ok()) status = pose_from_msg(image->camera.t_r_c(), "image camera T_R_C", &T_R_C);
  if (status.ok()) status = surface_codes::camera_from_msg(image->camera, &camera);
  if (status.ok() && image->pixels.empty()) status = Status::Error("image has no pixels");
  if (!status.ok()) {
    emit_invalid(ctx, kBadInput, status.message());
    return status;
  }

  const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;  // eq. 3
  ctx.emit(prediction_camera_, pose_to_msg(T_C_O, ctx.stamp_ns(), "camera", "object"));

  std::array<Eigen::Vector3d, 8> corners_C;
  for (int k = 0; k < 8; ++k) corners_C[k] = T_C_O * corners_O_[k];  // eqs. 4-5
  const ProjectedBox projected = project_box(corners_C, camera, options_.near_plane_m);  // eqs. 6-7
  if (projected.visibility == Visibility::kBehindCamera) {
    emit_invalid(ctx, kBehindCamera, "predicted object is behind the camera");
    return Status::Ok();
  }
  if (!overlaps_image(projected.box, image->pixels.cols, image->pixels.rows)) {
    emit_invalid(ctx, kOutsideImage, "predicted object is outside the image");
    return Status::Ok();
  }
  if (projected.visibility == Visibility::kClippedAtNearPlane) ++clipped_;

  emit_roi(ctx, {roi_image_, roi_}, *image, projected.box, options_.roi,
           projected.visibility == Visibility::kInFront ? "ok" : "ok, box cut at the near plane");
  return Status::Ok();
}

Status PoseToBboxNode::close(Context& ctx) {
  int64_t invalid = 0;
  for (int64_t n : invalid_) invalid += n;
  ctx.log().info("{} frames, {} RoIs ({} cut at the near plane), {} without: {} {}, {} {}, {} {}, {} {}, {} {}",
                 frames_, frames_ - invalid, clipped_, invalid, invalid_[0], kReasonNames[0], invalid_[1],
                 kReasonNames[1], invalid_[2], kReasonNames[2], invalid_[3], kReasonNames[3], invalid_[4],
                 kReasonNames[4]);
  return Status::Ok();
}

}  // namespace pushflow::pose_to_bbox
