// libFuzzer harness: the BOP JSON readers of pose_metrics (scene_gt.json, models_info.json, camera.json,
// scene_camera.json, scene_gt_info.json's visib_fract and boxes), all on one input, as bop_player and
// pushflow-pose-metrics read a dataset. Whatever the bytes, each returns a Status; what it accepts is ordered by
// image id, as the readers promise.
#include "fuzz_util.h"

#include <pose_metrics/bop_ground_truth.h>
#include <pose_metrics/box_records.h>

namespace pm = pushflow::pose_metrics;

namespace {

void check(const pushflow::Status& status) {
  if (!status.ok()) PUSHFLOW_FUZZ_CHECK(!status.message().empty());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".json");

  std::vector<pm::GtPose> poses;
  const pushflow::Status gt = pm::read_scene_gt(path, &poses);
  check(gt);
  if (gt.ok()) {
    for (size_t i = 1; i < poses.size(); ++i) PUSHFLOW_FUZZ_CHECK(poses[i - 1].im_id <= poses[i].im_id);
  }
  std::map<int, double> diameters;
  check(pm::read_models_info_diameters(path, &diameters));
  pm::BopCamera camera;
  check(pm::read_bop_camera(path, &camera));
  std::vector<pm::SceneCamera> cameras;
  const pushflow::Status scene_camera = pm::read_scene_camera(path, &cameras);
  check(scene_camera);
  if (scene_camera.ok()) {
    for (size_t i = 1; i < cameras.size(); ++i) PUSHFLOW_FUZZ_CHECK(cameras[i - 1].im_id <= cameras[i].im_id);
  }
  std::map<int, std::vector<double>> visib;
  check(pm::read_scene_gt_visib_fract(path, &visib));
  // scene_gt.json and scene_gt_info.json in one: an input holding both kinds of entry reaches the box matching.
  std::vector<pm::BoxRecord> boxes;
  check(pm::read_scene_gt_boxes(path, path, "bbox_obj", 1, &boxes));
  check(pm::read_scene_gt_boxes(path, path, "bbox_visib", 1, &boxes));
  return 0;
}
