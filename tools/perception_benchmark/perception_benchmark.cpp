// perception_benchmark: the per-call cost of every perception stage, in one run, on one thread, on the same
// simulated 640 x 360 frame (a push's start, the box in contact about 1.2 m in front of the camera, its true pose used
// for the RoI). Each stage is its plugin, loaded as a graph loads it and fired through the SDK's test double of the
// context (pushflow/testing/fake_process_context.h), so the figures are the nodes' own process() calls:
//
//   pose_to_bbox   frame chain, projection, square, pad, crop and resize to the RoI (the prediction-based RoI)
//   zebrapose      the code network's forward pass on that RoI and the decoding into 2D-3D pairs
//   pnp            RANSAC (P3P + LM) on zebrapose's pairs, 150 and 25 hypotheses
//   region_tracker the region tracker on the whole frame, seeded 5 mm and 1 degree off the truth (in place of
//                  zebrapose + pnp)
//   cnn_detector   the full-frame detector: letterbox, forward, decode, square, pad, crop (the RoI it replaces)
//
// and the ratio cnn_detector / pose_to_bbox. Usage (--help prints it):
//
//   build/<dir>/bin/perception_benchmark [--zebrapose CARD] [--detector CARD] [--fixtures] [--iterations N]
//                                        [--confidence C] [--threshold-px T] [--save-frame PNG]
//
// By default the nodes load their shipped models (plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt and
// plugins/loop/cnn_detector/assets/cnn_detector.model.pbtxt); --fixtures uses the random-weights test fixtures (a tiny
// network's cost, not the trained model's).

#include <pushflow/image.h>
#include <pushflow/pushflow.h>
#include <pushflow/runtime/plugin_loader.h>
#include <pushflow/testing/benchmark.h>
#include <pushflow/testing/fake_process_context.h>
#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

using namespace pushflow;

namespace {

constexpr char kUsage[] =
    "usage: perception_benchmark [--zebrapose CARD] [--detector CARD] [--fixtures] [--iterations N] "
    "[--confidence C] [--threshold-px T] [--save-frame PNG]\n"
    "\n"
    "Per-call medians of each perception plugin's process(), one thread, one simulated 640 x 360 frame (a push's\n"
    "start, RoI from the true pose): pose_to_bbox (projection + crop), zebrapose (forward + decode on the RoI), pnp\n"
    "(RANSAC 150 and 25 hypotheses on zebrapose's pairs), region_tracker (the whole frame, seeded 5 mm off the\n"
    "truth), cnn_detector (full-frame forward + decode + crop), and cnn_detector / pose_to_bbox.\n"
    "\n"
    "  --zebrapose CARD   code network card (default: the node's, plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt)\n"
    "  --detector CARD    detector card (default: the node's, plugins/loop/cnn_detector/assets/cnn_detector.model.pbtxt)\n"
    "  --fixtures         use the random-weights test fixtures (plugins/loop/*/test_assets) for both networks\n"
    "  --iterations N     timed calls of each network (default 20; the cheap stages run more)\n"
    "  --confidence C     RANSAC early-termination confidence (default 1: every hypothesis runs)\n"
    "  --threshold-px T   RANSAC inlier threshold, px (default 8, as the vision graphs' pnp)\n"
    "  --save-frame PNG   also write the frame to PNG and its RoI to PNG.roi.png\n"
    "\n"
    "Plugins are found as a graph finds them ($PUSHFLOW_PLUGIN_PATH, then the build's plugin folder).\n"
    "Example: build/release/bin/perception_benchmark\n";

const char kZebraPoseFixture[] = "plugins/loop/zebrapose/test_assets/tiny.model.pbtxt";
const char kDetectorFixture[] = "plugins/loop/cnn_detector/test_assets/tiny_detector.model.pbtxt";

bool fail(const Status& status, const std::string& what) {
  if (status.ok()) return false;
  std::fprintf(stderr, "perception_benchmark: %s: %s\n", what.c_str(), status.message().c_str());
  return true;
}

// One plugin's node with its context, opened with `params`.
struct Stage {
  runtime::NodePtr node{nullptr, nullptr};
  std::unique_ptr<testing::FakeProcessContext> ctx;

  Status open(runtime::PluginLoader& loader, const std::string& plugin,
              const std::vector<std::pair<std::string, ParamValue>>& params) {
    const runtime::LoadedPlugin* loaded = nullptr;
    PF_RETURN_IF_ERROR(loader.load(plugin, &loaded));
    node = loaded->create();
    ctx = std::make_unique<testing::FakeProcessContext>(*node, plugin);
    for (const auto& [name, value] : params) ctx->set_param(name, value);
    return node->open(*ctx).prepend(plugin + ": ");
  }
  // Times `calls` process() calls after one untimed; false when one fails.
  bool time(int calls, testing::Timing* timing) {
    bool ok = true;
    testing::BenchmarkOptions options;
    options.warmup = 1;
    options.iterations = calls;
    *timing = testing::time_calls(options, [&](int) {
      ctx->clear_outputs();
      ok = ok && !fail(node->process(*ctx), ctx->node_name());
    });
    return ok;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string zebrapose_card, detector_card, save_path;
  bool fixtures = false;
  int iterations = 20;
  double confidence = 1.0;
  double threshold_px = 8.0;  // the vision graphs' pnp threshold_px
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (arg == "--zebrapose" && i + 1 < argc) {
      zebrapose_card = argv[++i];
    } else if (arg == "--detector" && i + 1 < argc) {
      detector_card = argv[++i];
    } else if (arg == "--save-frame" && i + 1 < argc) {
      save_path = argv[++i];
    } else if (arg == "--fixtures") {
      fixtures = true;
    } else if (arg == "--iterations" && i + 1 < argc) {
      iterations = std::atoi(argv[++i]);
    } else if (arg == "--confidence" && i + 1 < argc) {
      confidence = std::atof(argv[++i]);
    } else if (arg == "--threshold-px" && i + 1 < argc) {
      threshold_px = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "perception_benchmark: unknown argument %s\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  if (iterations < 5) {
    std::fprintf(stderr, "perception_benchmark: --iterations must be at least 5\n");
    return 2;
  }
  if (fixtures) {
    if (zebrapose_card.empty()) zebrapose_card = kZebraPoseFixture;
    if (detector_card.empty()) detector_card = kDetectorFixture;
  }
  cv::setNumThreads(1);  // every stage on one thread, as a node beside others

  // The frame: the simulated world at a push's start, its camera with T_W_C, and the true pose as the prediction.
  std::unique_ptr<sim::PushWorld> world;
  if (fail(sim::PushWorld::create(sim::PushWorldConfig{}, &world), "simulated world")) return 1;
  world->reset(/*seed=*/7);
  std::unique_ptr<sim::CameraRenderer> renderer;
  sim::RenderedFrame rendered;
  if (fail(sim::CameraRenderer::create(*world, &renderer), "renderer")) return 1;
  if (fail(renderer->render(*world, {true, false, false}, &rendered), "render")) return 1;
  const camera::PinholeCamera k = world->intrinsics();
  constexpr int64_t kStamp = 1'000'000'000;
  ImageFrame frame;
  frame.pixels = rendered.rgb;
  frame.camera = camera_info_to_msg(k.width, k.height, k.fx, k.fy, k.cx, k.cy, world->T_R_C(), kStamp);
  if (fail(stamp_camera_pose(world->T_W_R(), kStamp, &frame.camera), "camera pose")) return 1;
  const msg::Pose truth = pose_to_msg(world->T_W_O(), kStamp, frames::kWorld, frames::kObject);

  runtime::PluginLoader loader(runtime::PluginLoader::default_search_path());
  Stage bbox, codes, detector;
  if (fail(bbox.open(loader, "pose_to_bbox", {}), "open")) return 1;
  std::vector<std::pair<std::string, ParamValue>> code_params, detector_params;
  if (!zebrapose_card.empty()) code_params.push_back({"model", zebrapose_card});
  if (!detector_card.empty()) detector_params.push_back({"model", detector_card});
  if (fail(codes.open(loader, "zebrapose", code_params), "open")) return 1;
  if (fail(detector.open(loader, "cnn_detector", detector_params), "open")) return 1;

  bbox.ctx->set_stamp_ns(kStamp);
  bbox.ctx->set_input("image", frame, kStamp);
  bbox.ctx->set_input("prediction", truth, kStamp);
  testing::Timing projection;
  if (!bbox.time(std::max(1000, 50 * iterations), &projection)) return 1;
  const RoiFrame* roi = bbox.ctx->last_output<RoiFrame>("roi");
  if (!roi || !roi->geometry.valid()) {
    std::fprintf(stderr, "perception_benchmark: no RoI: %s\n", roi ? roi->geometry.status().c_str() : "none");
    return 1;
  }
  const RoiFrame the_roi = *roi;

  if (!save_path.empty()) {
    cv::Mat bgr;
    cv::cvtColor(frame.pixels, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(save_path, bgr);
    cv::cvtColor(the_roi.crop.pixels, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(save_path + ".roi.png", bgr);
  }

  codes.ctx->set_stamp_ns(kStamp);
  codes.ctx->set_input("roi", the_roi, kStamp);
  testing::Timing coding;
  if (!codes.time(iterations, &coding)) return 1;
  const msg::Correspondences pairs = *codes.ctx->last_output<msg::Correspondences>("correspondences");

  struct PnpRun {
    int hypotheses;
    Stage stage;
    testing::Timing timing;
    std::string result;
  };
  std::vector<PnpRun> pnp_runs(2);
  pnp_runs[0].hypotheses = 150;
  pnp_runs[1].hypotheses = 25;
  const Eigen::Isometry3d T_C_O = world->T_R_C().inverse() * world->T_W_R().inverse() * world->T_W_O();
  for (PnpRun& run : pnp_runs) {
    if (fail(run.stage.open(loader, "pnp", {{"iterations", int64_t{run.hypotheses}}, {"confidence", confidence},
                                            {"threshold_px", threshold_px}, {"use_initial_guess", false}}),
             "open")) {
      return 2;
    }
    run.stage.ctx->set_stamp_ns(kStamp);
    run.stage.ctx->set_input("correspondences", pairs, kStamp);
    if (!run.stage.time(std::max(50, 5 * iterations), &run.timing)) return 1;
    char result[160];
    const msg::Pose* pose = run.stage.ctx->last_output<msg::Pose>("object_pose_camera");
    const double inliers = run.stage.ctx->last_output<msg::Scalar>("status")->value();
    if (pose) {
      const Eigen::Vector3d dt = pose_from_msg(*pose).translation() - T_C_O.translation();
      std::snprintf(result, sizeof result, "%.0f inliers, translation error %.1f mm", inliers, 1000 * dt.norm());
    } else {
      std::snprintf(result, sizeof result, "no pose");
    }
    run.result = result;
  }

  // The region tracker on the whole frame, seeded as in the loop by a prediction a little off the truth (5 mm,
  // 1 degree); every call is seeded anew, so each one runs the whole coarse-to-fine schedule.
  Stage tracker;
  if (fail(tracker.open(loader, "region_tracker", {}), "open")) return 1;
  Eigen::Isometry3d seed = world->T_W_O();
  seed.translation() += Eigen::Vector3d(0.003, -0.004, 0.0);
  seed.linear() = seed.linear() * Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tracker.ctx->set_stamp_ns(kStamp);
  tracker.ctx->set_input("image", frame, kStamp);
  tracker.ctx->set_input("seed", pose_to_msg(seed, kStamp, frames::kWorld, frames::kObject), kStamp);
  testing::Timing tracking;
  if (!tracker.time(std::max(200, 10 * iterations), &tracking)) return 1;
  std::string tracked = "no pose";
  if (const msg::Pose* pose = tracker.ctx->last_output<msg::Pose>("object_pose_camera")) {
    const Eigen::Vector3d dt = pose_from_msg(*pose).translation() - T_C_O.translation();
    char text[96];
    std::snprintf(text, sizeof text, "seed 5.0 mm off -> %.1f mm, confidence %.2f", 1000 * dt.norm(),
                  tracker.ctx->last_output<msg::Scalar>("confidence")->value());
    tracked = text;
  }

  detector.ctx->set_stamp_ns(kStamp);
  detector.ctx->set_input("image", frame, kStamp);
  testing::Timing detecting;
  if (!detector.time(iterations, &detecting)) return 1;
  const double score = detector.ctx->last_output<msg::Scalar>("score")->value();

  std::printf("frame %d x %d (simulated), box %.2f m from the camera, RoI %.1f px a side -> %u x %u, OpenCV threads %d\n",
              frame.pixels.cols, frame.pixels.rows, T_C_O.translation().norm(),
              the_roi.geometry.scale() * the_roi.geometry.size(), the_roi.geometry.size(), the_roi.geometry.size(),
              cv::getNumThreads());
  std::printf("zebrapose model: %s; detector model: %s\n\n",
              zebrapose_card.empty() ? "the node's default (shipped)" : zebrapose_card.c_str(),
              detector_card.empty() ? "the node's default (shipped)" : detector_card.c_str());
  const testing::BenchmarkTable table({"stage (process() per call)", "mean ms", "median ms", "p99 ms", "calls",
                                       "result"});
  const auto row = [&table](const std::string& stage, const testing::Timing& t, const std::string& result) {
    table.row({stage, testing::cell(t.mean_ms), testing::cell(t.p50_ms), testing::cell(t.p99_ms),
               std::to_string(t.iterations), result});
  };
  row("pose_to_bbox (projection + crop)", projection, "RoI from the true pose");
  row("zebrapose (forward + decode on the RoI)", coding, std::to_string(pairs.pair_size()) + " pairs");
  for (const PnpRun& run : pnp_runs) {
    row("pnp (RANSAC " + std::to_string(run.hypotheses) + " hypotheses + LM)", run.timing, run.result);
  }
  row("region_tracker (contour lines, 4 scales x 2 steps, full frame)", tracking, tracked);
  char detected[96];
  std::snprintf(detected, sizeof detected, "score %.2f", score);
  row("cnn_detector (full-frame forward + decode + crop)", detecting, detected);
  std::printf("\nratio of medians, cnn_detector / pose_to_bbox: %.0f\n", detecting.p50_ms / projection.p50_ms);
  return 0;
}
