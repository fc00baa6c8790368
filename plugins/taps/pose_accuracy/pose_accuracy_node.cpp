// pose_accuracy: see pose_accuracy_node.h.
#include "pose_accuracy_node.h"

#include <pose_metrics/model_points.h>
#include <pose_metrics/pose_accuracy.h>
#include <pose_metrics/ply_model.h>
#include <pushflow/assets.h>

#include <algorithm>
#include <cmath>

namespace pushflow {
namespace {

// An id from an input, when one is connected and has arrived: a non-negative integer.
Status read_id(const msg::Scalar* in, const char* port, int* id) {
  if (!in) return Status::Ok();
  const double v = in->value();
  PF_CHECK(v >= 0 && v <= 1e9 && v == std::floor(v)) << "input '" << port << "': " << v << " is not a BOP id";
  *id = static_cast<int>(v);
  return Status::Ok();
}
// The image area a RoI covers: image = (x0, y0) + roi pixel * scale, integer coordinates at pixel centres.
pose_metrics::Box2d roi_box(const msg::Roi& r) {
  const double half = 0.5 * r.scale();
  return {r.x0() - half, r.y0() - half, r.x0() + (r.size() - 0.5) * r.scale(), r.y0() + (r.size() - 0.5) * r.scale()};
}

}  // namespace

PoseAccuracy::PoseAccuracy() {
  estimate_ = declare_input<msg::Pose>("estimate_camera", "estimated T_C_O (e.g. pnp.object_pose_camera); drives");
  truth_ = declare_input<msg::Pose>("truth", "ground-truth T_W_O", InputWiring::latest_before().interpolated());
  roi_ = declare_input<RoiFrame>("roi", "the frame's RoI (pose_to_bbox.roi): its camera (K, T_W_C) places the truth "
                                         "in the camera frame; a valid one is scored for mIoU",
                                 InputWiring::latest_before());
  scene_id_in_ = declare_input<msg::Scalar>("scene_id", "BOP scene id of the frame (bop_player.scene_id); else the "
                                            "parameter", InputWiring::latest_before().optional());
  im_id_in_ = declare_input<msg::Scalar>("im_id", "BOP image id of the frame (bop_player.im_id); else a frame counter",
                                         InputWiring::latest_before().optional());
  bind_param("pad_ratio", &options_.pad_ratio, "padding of the ground-truth RoI, as pose_to_bbox's", {1, 10});
  bind_param("model", &options_.model, "object model PLY (mm)");
  bind_param("results_csv", &options_.results_csv, "BOP results CSV to write; empty = none");
  bind_param("scene_id", &options_.scene_id, "scene_id of the CSV rows", {0, 1e9});
  bind_param("obj_id", &options_.obj_id, "obj_id of the CSV rows", {0, 1e9});
}

Status PoseAccuracy::open(Context&) {
  std::string model_path;
  PF_RETURN_IF_ERROR(resolve_param_path("model", options_.model, &model_path));
  PF_RETURN_IF_ERROR(pose_metrics::load_model_points_m(model_path, 1000, &points_m_, &diameter_m_)
                         .prepend("parameter 'model': "));
  pose_metrics::PlyModel model;
  PF_RETURN_IF_ERROR(pose_metrics::read_ply(model_path, &model).prepend("parameter 'model': "));
  Eigen::AlignedBox3d box;
  for (const auto& v : model.vertices) box.extend(v * 1e-3);  // mm -> m
  for (int i = 0; i < 8; ++i) box_corners_m_.push_back(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  if (!options_.results_csv.empty())
    PF_RETURN_IF_ERROR(writer_.open(options_.results_csv).prepend("parameter 'results_csv': "));
  return Status::Ok();
}

Status PoseAccuracy::process(ProcessContext& ctx) {
  const RoiFrame& roi = *ctx.input(roi_);
  PF_CHECK(ctx.input_stamp_ns(roi_) == ctx.stamp_ns())
      << "input 'roi': the latest RoI is from " << ctx.input_stamp_ns(roi_).value_or(-1) << " ns, not the estimate's "
      << ctx.stamp_ns() << " ns: wire roi from the RoI node whose frames the estimates come from";
  Eigen::Isometry3d T_C_O, T_W_O, T_W_C;
  PF_RETURN_IF_ERROR(pose_from_msg(*ctx.input(estimate_), "estimate_camera", &T_C_O));
  PF_RETURN_IF_ERROR(pose_from_msg(*ctx.input(truth_), "truth", &T_W_O));
  PF_RETURN_IF_ERROR(camera_pose_from_msg(roi.crop.camera, &T_W_C).prepend("input 'roi': "));
  const Eigen::Isometry3d T_C_O_truth = T_W_C.inverse() * T_W_O;
  errors_m_.push_back(pose_metrics::add_error(T_C_O, T_C_O_truth, points_m_));
  if (roi.geometry.valid()) {
    camera::PinholeCamera camera;
    PF_RETURN_IF_ERROR(camera::camera_from_msg(roi.crop.camera, &camera).prepend("input 'roi': "));
    ious_.push_back(
        pose_metrics::box_iou(roi_box(roi.geometry), truth_roi_box(T_C_O_truth, camera, options_.pad_ratio)));
  }
  if (!options_.results_csv.empty()) {
    int scene_id = static_cast<int>(options_.scene_id), im_id = frame_;
    PF_RETURN_IF_ERROR(read_id(ctx.input(scene_id_in_), "scene_id", &scene_id));
    PF_RETURN_IF_ERROR(read_id(ctx.input(im_id_in_), "im_id", &im_id));
    ++frame_;
    PF_RETURN_IF_ERROR(writer_.write(
        pose_metrics::BopResult::from_pose(scene_id, im_id, static_cast<int>(options_.obj_id), 1.0, T_C_O, -1.0)));
  }
  return Status::Ok();
}

Status PoseAccuracy::close(Context& ctx) {
  if (!options_.results_csv.empty()) PF_RETURN_IF_ERROR(writer_.close());
  if (errors_m_.empty()) return Status::Ok();
  double sum = 0;
  for (double e : errors_m_) sum += e;
  ctx.record_metric("add_mm", 1000.0 * sum / static_cast<double>(errors_m_.size()));
  ctx.record_metric("auc_add_thesis", pose_metrics::auc_of_add(errors_m_, diameter_m_));
  ctx.record_metric("bop_add_recall", pose_metrics::bop_add_recall(errors_m_, diameter_m_));
  ctx.record_metric("estimates", static_cast<double>(errors_m_.size()));
  if (!ious_.empty()) {
    double iou_sum = 0;
    for (double v : ious_) iou_sum += v;
    ctx.record_metric("roi_miou", iou_sum / static_cast<double>(ious_.size()));
    // A RoI that misses the box (another object, or nothing): a detector's false positive.
    ctx.record_metric("rois_off_target",
                      static_cast<double>(std::count_if(ious_.begin(), ious_.end(), [](double v) { return v < 0.1; })));
    ctx.record_metric("rois_valid", static_cast<double>(ious_.size()));
  }
  return Status::Ok();
}

// The square, padded box around the projected corners of the object at its true pose (corners behind the camera
// are left out).
pose_metrics::Box2d PoseAccuracy::truth_roi_box(const Eigen::Isometry3d& T_C_O, const camera::PinholeCamera& camera,
                                           double pad_ratio) const {
  Eigen::AlignedBox2d box;
  for (const auto& c : box_corners_m_) {
    const Eigen::Vector3d p = T_C_O * c;
    if (p.z() > 1e-3) box.extend(camera.project(p));
  }
  if (box.isEmpty()) return {};
  const Eigen::Vector2d centre = box.center();
  const double half = 0.5 * pad_ratio * box.sizes().maxCoeff();
  return {centre.x() - half, centre.y() - half, centre.x() + half, centre.y() + half};
}

}  // namespace pushflow
