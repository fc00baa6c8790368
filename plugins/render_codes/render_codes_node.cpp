#include "render_codes_node.h"

#include "code_noise.h"

#include <pushflow/assets.h>

#include "surface_codes/code_map.h"
#include "surface_codes/code_map_decoder.h"
#include "surface_codes/message_geometry.h"
#include "surface_codes/triangle_mesh.h"

#include <spdlog/spdlog.h>

namespace pushflow::render_codes {

RenderCodesNode::RenderCodesNode() {
  roi_ = declare_input<msg::Roi>("roi", "the RoI to render the codes over; drives the node");
  object_pose_ = declare_input<msg::Pose>("object_pose", "T_W_O ground truth",
                                         InputWiring::latest_before().interpolated());
  robot_pose_ = declare_input<msg::Pose>("robot_pose", "T_W_R", InputWiring::latest_before().interpolated());
  camera_info_ = declare_input<msg::CameraInfo>("camera_info", "K and T_R_C", InputWiring::latest_before());
  correspondences_ = declare_output<msg::Correspondences>(
      "correspondences", "image pixels <-> object points from ground-truth codes (ablation, not an estimate)");

  bind_param("model", &options_.model, "object model PLY the rays are cast against (a path or a shared asset name)");
  bind_param("model_metres_per_unit", &options_.model_metres_per_unit, "metres per model unit", {1e-6, 1e3});
  bind_param("codes", &options_.codes,
             "surface code book of that model (pushflow-surface-codes; a path or a shared asset name)");
  bind_param("output_stride", &options_.output_stride, "RoI pixels per code map cell (ZebraPose: 2)", {1, 64});
  bind_param("bit_flip_prob_first", &options_.bit_flip_prob_first, "flip probability of the most significant bit",
             {0.0, 1.0});
  bind_param("bit_flip_prob_last", &options_.bit_flip_prob_last,
             "flip probability of the finest bit (linear ramp between)", {0.0, 1.0});
  bind_param("mask_erosion_cells", &options_.mask_erosion_cells, "mask erosion radius, code map cells", {0, 32});
}

Status RenderCodesNode::open(Context& ctx) {
  std::string model_path, codes_path;
  surface_codes::TriangleMesh mesh;
  PF_RETURN_IF_ERROR(surface_codes::read_object_model(options_.model, options_.model_metres_per_unit, "model", &mesh,
                                                      &model_path));
  PF_RETURN_IF_ERROR(resolve_path(options_.codes, &codes_path));
  PF_RETURN_IF_ERROR(surface_codes::CodeBook::read(codes_path, &book_));
  renderer_ = std::make_unique<surface_codes::CodeMapRenderer>(std::move(mesh), book_);
  flip_probability_ =
      flip_probability_ramp(book_.levels(), options_.bit_flip_prob_first, options_.bit_flip_prob_last);
  rng_.seed(ctx.seed());
  ctx.log().info("ground-truth code maps (ablation): {} levels from {}, mesh {}", book_.levels(), codes_path,
                 model_path);
  return Status::Ok();
}

void RenderCodesNode::emit_empty(ProcessContext& ctx, const std::string& why) {
  if (++empty_ <= 3 || empty_ % 100 == 0) {
    ctx.log().warn("RoI at {} ns: no correspondences, {} ({} such RoIs so far)", ctx.stamp_ns(), why, empty_);
  }
  msg::Correspondences none;
  ctx.emit(correspondences_, std::move(none));
}

Status RenderCodesNode::process(ProcessContext& ctx) {
  ++rois_;
  const msg::Roi* roi = ctx.input(roi_);
  const msg::Pose* object_pose = ctx.input(object_pose_);
  const msg::Pose* robot_pose = ctx.input(robot_pose_);
  const msg::CameraInfo* camera_info = ctx.input(camera_info_);
  if (!roi) return Status::Error("fired without a RoI");
  if (!roi->valid()) {
    emit_empty(ctx, "the RoI is invalid (" + roi->status() + ")");
    return Status::Ok();
  }
  if (!object_pose || !robot_pose || !camera_info) {
    emit_empty(ctx, !object_pose ? "no object pose" : !robot_pose ? "no robot pose" : "no camera info");
    return Status::Ok();
  }

  surface_codes::RoiGeometry geometry;
  Eigen::Isometry3d T_W_O, T_W_R, T_R_C;
  surface_codes::PinholeCamera camera;
  Status status = surface_codes::RoiGeometry::from_msg(*roi, &geometry);
  if (status.ok()) status = pose_from_msg(*object_pose, "object_pose", &T_W_O);
  if (status.ok()) status = pose_from_msg(*robot_pose, "robot_pose", &T_W_R);
  if (status.ok()) status = pose_from_msg(camera_info->t_r_c(), "camera_info T_R_C", &T_R_C);
  if (status.ok()) status = surface_codes::camera_from_msg(*camera_info, &camera);
  const int64_t stride = options_.output_stride;
  if (status.ok() && geometry.size % stride != 0) {
    status = StatusBuilder() << "RoI size " << geometry.size << " is not a multiple of output_stride " << stride;
  }
  if (!status.ok()) {
    emit_empty(ctx, status.message());
    return status;
  }

  const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
  const int map_size = static_cast<int>(geometry.size / stride);
  const surface_codes::RenderedCodeMap rendered = renderer_->render(T_C_O, camera, geometry, map_size);
  std::vector<cv::Mat> channels = surface_codes::class_map_to_channels(rendered.class_map, book_.levels());
  flip_code_bits(flip_probability_, &rng_, &channels);
  erode_mask(options_.mask_erosion_cells, &channels[0]);

  msg::Correspondences out;
  out.mutable_header()->set_frame_id("camera");
  PF_RETURN_IF_ERROR(surface_codes::decode_code_map(channels, geometry, book_, {}, &out));
  pairs_ += out.pair_size();
  ctx.emit(correspondences_, std::move(out));
  return Status::Ok();
}

Status RenderCodesNode::close(Context& ctx) {
  ctx.log().info("{} RoIs, {} without correspondences, {:.1f} pairs per RoI on average", rois_, empty_,
                 rois_ > empty_ ? static_cast<double>(pairs_) / (rois_ - empty_) : 0.0);
  return Status::Ok();
}

}  // namespace pushflow::render_codes
