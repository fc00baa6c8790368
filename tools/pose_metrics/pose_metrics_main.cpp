// pushflow-pose-metrics: scores pose estimates in a BOP results CSV against a BOP scene's ground truth and prints
// ADD, the AUC of ADD as the thesis computes it, and BOP's ADD recall at 0.1 d. See --help.

#include "pose_metrics/bop_ground_truth.h"
#include "pose_metrics/bop_results.h"
#include "pose_metrics/box_records.h"
#include "pose_metrics/model_points.h"
#include "pose_metrics/pose_evaluation.h"

#include <tool_cli.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace pushflow;
using namespace pushflow::pose_metrics;

constexpr const char* kUsage = R"(usage: pushflow-pose-metrics --results RESULTS.csv --scene-gt scene_gt.json --model obj.ply [options]
       pushflow-pose-metrics --results RESULTS.csv --split DATASET/test --model obj.ply [options]

Scores the pose estimates of a BOP results CSV (scene_id,im_id,obj_id,score,R,t,time) against the ground truth of
one BOP scene, or of every scene of a split (--split: each subfolder with a scene_gt.json, named by its scene id),
and prints, per object:
  ADD            mean distance of model points under the estimated and true pose (mm), mean and median over
                 the estimated instances
  AUC of ADD     the thesis' metric: recall averaged over thresholds 0.02 d .. 0.10 d in steps of 0.01 d
  recall 0.1d    BOP's ADD accuracy: fraction of instances with ADD < 0.1 d
Instances without an estimate count as misses in both recalls. d is the object diameter.

required: --results, --model, and one of --scene-gt and --split)";

int fail(const std::string& message) {
  std::fprintf(stderr, "pushflow-pose-metrics: %s\n", message.c_str());
  return 1;
}

bool parse_int(const std::string& text, int* value) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') return false;
  *value = static_cast<int>(v);
  return true;
}

bool parse_double(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0';
}

// The scene id of --scene-gt: --scene-id, else its folder's name (000002 -> 2), else the results' only scene.
Status scene_id_of(std::map<std::string, std::string>& args, const std::vector<BopResult>& results, int* scene_id) {
  if (args.count("--scene-id")) {
    PF_CHECK(parse_int(args["--scene-id"], scene_id)) << "--scene-id must be an integer";
    return Status::Ok();
  }
  const std::string folder = std::filesystem::path(args["--scene-gt"]).parent_path().filename().string();
  if (parse_int(folder, scene_id)) return Status::Ok();
  std::set<int> scenes;
  for (const BopResult& r : results) scenes.insert(r.scene_id);
  PF_CHECK(scenes.size() == 1) << "cannot tell which scene '" << args["--scene-gt"]
                               << "' belongs to (its folder is not a number and the results hold " << scenes.size()
                               << " scenes): pass --scene-id";
  *scene_id = *scenes.begin();
  return Status::Ok();
}

// Every scene of a BOP split folder: the subfolders named by a number that hold a scene_gt.json.
Status read_split_ground_truth(const std::string& split_dir,
                               std::vector<std::pair<int, std::vector<GtPose>>>* scenes) {
  namespace fs = std::filesystem;
  PF_CHECK(fs::is_directory(split_dir)) << "--split '" << split_dir << "' is not a folder";
  for (const auto& entry : fs::directory_iterator(split_dir)) {
    int scene_id = 0;
    const fs::path gt_path = entry.path() / "scene_gt.json";
    if (!entry.is_directory() || !parse_int(entry.path().filename().string(), &scene_id) || !fs::exists(gt_path)) {
      continue;
    }
    std::vector<GtPose> gt;
    PF_RETURN_IF_ERROR(read_scene_gt(gt_path.string(), &gt));
    scenes->emplace_back(scene_id, std::move(gt));
  }
  std::sort(scenes->begin(), scenes->end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  PF_CHECK(!scenes->empty()) << "--split '" << split_dir << "' holds no scene folder with a scene_gt.json";
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  // The options given, by flag name (the names the checks below and scene_id_of() use).
  std::map<std::string, std::string> args;
  CLI::App app{"", "pushflow-pose-metrics"};
  pushflow::tool_cli::configure(&app, kUsage);
  auto text = [&](const char* flag, const char* value_name, const char* doc) {
    return app.add_option_function<std::string>(flag, [&args, flag](const std::string& v) { args[flag] = v; }, doc)
        ->option_text(value_name);
  };
  text("--results", "FILE", "BOP results CSV")->required();
  text("--scene-gt", "FILE", "the scene's scene_gt.json, or");
  text("--split", "DIR", "a split folder of a BOP dataset: all its scenes together");
  text("--model", "FILE", "the object model (ASCII PLY, mm); ADD is averaged over points sampled on its surface")
      ->required();
  text("--models-info", "FILE", "models_info.json: take the diameter from it instead of the model's vertices");
  text("--scene-id", "N",
       "the scene the ground truth belongs to (default: the name of scene_gt.json's folder, e.g.\n"
       "000002 -> 2, else the single scene id in the results)")
      ->transform(tool_cli::Integer(0, 999999));
  text("--obj-id", "N", "evaluate only this object (default: every object in the ground truth)")
      ->transform(tool_cli::Integer(0, 999999));
  text("--points", "N", "surface points for ADD (default 1000)")->transform(tool_cli::Integer(1, 10000000));
  text("--auc-min", "F", "AUC threshold range as fractions of d (default 0.02 and 0.10)")
      ->transform(tool_cli::Number(0.0, 1.0, true));
  text("--auc-max", "F", "the range's upper end (default 0.10)")->transform(tool_cli::Number(0.0, 1.0, true));
  text("--summary", "FILE", "write the summary as JSON (needs a single object)");
  text("--boxes", "FILE",
       "estimated image boxes, CSV scene_id,im_id,obj_id,x0,y0,x1,y1 (e.g. the RoI boxes of a run):\n"
       "adds their mIoU against the ground-truth boxes of");
  text("--scene-gt-info", "FILE", "the scene's scene_gt_info.json, field");
  text("--gt-box", "FIELD", "bbox_obj (default: the whole object's box) or bbox_visib (its visible part)")
      ->transform(tool_cli::OneOf({"bbox_obj", "bbox_visib"}));
  if (const int rc = tool_cli::parse(&app, "pushflow-pose-metrics", argc, argv); rc >= 0) return rc;
  if (args.count("--scene-gt") == args.count("--split")) return fail("give one of --scene-gt and --split (see --help)");
  if (args.count("--split") && (args.count("--scene-id") || args.count("--boxes"))) {
    return fail("--scene-id and --boxes need a single scene (--scene-gt)");
  }

  int points = 1000;
  if (args.count("--points")) parse_int(args["--points"], &points);  // checked whole and positive above
  AucOptions auc;
  if (args.count("--auc-min")) parse_double(args["--auc-min"], &auc.min_fraction);
  if (args.count("--auc-max")) parse_double(args["--auc-max"], &auc.max_fraction);
  if (!(auc.min_fraction > 0.0 && auc.max_fraction >= auc.min_fraction && auc.max_fraction <= 1.0)) {
    return fail("need 0 < --auc-min <= --auc-max <= 1");
  }

  std::vector<BopResult> results;
  Status s = read_bop_results_file(args["--results"], &results);
  if (!s.ok()) return fail(s.message());

  std::vector<Eigen::Vector3d> model_points_m;
  double model_diameter_m = 0.0;
  s = load_model_points_m(args["--model"], points, &model_points_m, &model_diameter_m);
  if (!s.ok()) return fail(s.message());
  std::map<int, double> info_diameters_mm;
  if (args.count("--models-info")) {
    s = read_models_info_diameters(args["--models-info"], &info_diameters_mm);
    if (!s.ok()) return fail(s.message());
  }

  // The scenes scored: (scene id, its ground truth).
  std::vector<std::pair<int, std::vector<GtPose>>> scenes;
  if (args.count("--split")) {
    s = read_split_ground_truth(args["--split"], &scenes);
    if (!s.ok()) return fail(s.message());
  } else {
    std::vector<GtPose> ground_truth;
    s = read_scene_gt(args["--scene-gt"], &ground_truth);
    if (!s.ok()) return fail(s.message());
    if (ground_truth.empty()) return fail("'" + args["--scene-gt"] + "' has no annotated instances");
    int id = 0;
    s = scene_id_of(args, results, &id);
    if (!s.ok()) return fail(s.message());
    scenes.emplace_back(id, std::move(ground_truth));
  }
  const int scene_id = scenes.size() == 1 ? scenes.front().first : -1;
  size_t annotated = 0;
  for (const auto& [id, gt] : scenes) annotated += gt.size();

  std::set<int> objects;
  if (args.count("--obj-id")) {
    int obj_id = 0;
    parse_int(args["--obj-id"], &obj_id);  // checked above
    objects.insert(obj_id);
  } else {
    for (const auto& [id, gt] : scenes) {
      for (const GtPose& g : gt) objects.insert(g.obj_id);
    }
  }

  std::vector<BoxRecord> estimated_boxes, gt_boxes;
  const std::string gt_box_field = args.count("--gt-box") ? args["--gt-box"] : "bbox_obj";
  if (args.count("--boxes") != args.count("--scene-gt-info")) {
    return fail("--boxes and --scene-gt-info go together (mIoU needs both)");
  }
  if (args.count("--boxes")) {
    s = read_box_records_file(args["--boxes"], &estimated_boxes);
    if (!s.ok()) return fail(s.message());
    s = read_scene_gt_boxes(args["--scene-gt"], args["--scene-gt-info"], gt_box_field, scene_id, &gt_boxes);
    if (!s.ok()) return fail(s.message());
  }
  if (args.count("--summary") && objects.size() != 1) {
    return fail("--summary writes one object's summary: pass --obj-id (the scene has " +
                std::to_string(objects.size()) + " objects)");
  }

  if (!args.count("--split")) {
    std::printf("scene %d: ", scene_id);
  } else {
    std::printf("%zu scenes of '%s': ", scenes.size(), args["--split"].c_str());
  }
  std::printf("%zu results, %zu annotated instances; ADD over %zu surface points of '%s'\n", results.size(),
              annotated, model_points_m.size(), args["--model"].c_str());
  std::printf("%5s %8s %9s %9s %12s %14s %12s %12s %13s\n", "obj", "targets", "estimated", "d mm", "ADD mean mm",
              "ADD median mm", "AUC ADD", "recall 0.1d", "mean time ms");
  for (int obj_id : objects) {
    double diameter_m = model_diameter_m;
    if (args.count("--models-info")) {
      auto it = info_diameters_mm.find(obj_id);
      if (it == info_diameters_mm.end()) {
        return fail("'" + args["--models-info"] + "' has no diameter for object " + std::to_string(obj_id));
      }
      diameter_m = 1e-3 * it->second;
    }
    std::vector<InstanceEvaluation> instances;
    for (const auto& [id, gt] : scenes) {
      const auto scene_instances = evaluate_instances(results, gt, id, obj_id, model_points_m);
      instances.insert(instances.end(), scene_instances.begin(), scene_instances.end());
    }
    if (instances.empty()) return fail("the ground truth has no instance of object " + std::to_string(obj_id));
    PoseSummary summary = summarize(instances, scene_id, obj_id, diameter_m, auc);
    int boxes_matched = 0;
    if (args.count("--boxes")) {
      summary.miou = mean_iou_of_records(estimated_boxes, gt_boxes, scene_id, obj_id, &boxes_matched);
    }
    std::printf("%5d %8d %9d %9.1f %12.2f %14.2f %12.4f %12.4f %13.2f\n", obj_id, summary.targets,
                summary.estimated, 1000.0 * diameter_m, 1000.0 * summary.add_mean_m, 1000.0 * summary.add_median_m,
                summary.auc_add, summary.recall_add_01d,
                summary.mean_time_s >= 0.0 ? 1000.0 * summary.mean_time_s : -1.0);
    if (summary.miou) {
      std::printf("%5d mIoU %.4f over %d images with a box (against %s)\n", obj_id, *summary.miou, boxes_matched,
                  gt_box_field.c_str());
    }
    if (args.count("--summary")) {
      s = write_summary_json(args["--summary"], summary);
      if (!s.ok()) return fail(s.message());
    }
  }
  std::printf("AUC ADD: mean recall over %.2f d .. %.2f d (thesis); recall 0.1d: ADD < 0.1 d (BOP)\n",
              auc.min_fraction, auc.max_fraction);
  if (results.empty()) std::printf("note: the results file holds no estimates\n");
  return 0;
}
