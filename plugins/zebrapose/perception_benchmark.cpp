// perception_benchmark: the per-call cost of every perception stage, in one run, on one thread, on the same
// simulated 640 x 360 frame (a push's start, the box in contact about 1.2 m in front of the camera, its true pose used for the RoI):
//
//   pose_to_bbox   frame chain, projection, square, pad, crop and resize to the RoI (the prediction-based RoI)
//   zebrapose      the code network's forward pass on that RoI and the decoding into 2D-3D pairs
//   pnp            RANSAC (P3P + LM) on zebrapose's pairs, 150 and 25 hypotheses
//   cnn_detector   the full-frame detector: letterbox, forward, decode, square, pad, crop (the RoI it replaces)
//
// and the ratio cnn_detector / pose_to_bbox. Usage (--help prints it):
//
//   build/<dir>/bin/perception_benchmark [--zebrapose CARD] [--detector CARD] [--fixtures] [--iterations N]
//                                        [--confidence C] [--threshold-px T] [--save-frame PNG]
//
// By default it loads the shipped models (plugins/zebrapose/assets/zebrapose_small.model.pbtxt and
// plugins/cnn_detector/assets/cnn_detector.model.pbtxt); where one is missing it says so and uses the test fixture
// (random weights: a tiny network's cost, not the trained model's). --fixtures uses the fixtures outright.

#include "code_net.h"

#include "detection_decoder.h"
#include "detector_net.h"
#include "letterbox.h"
#include "roi_crop.h"
#include "roi_projection.h"

#include "model_card/model_card.h"
#include "pnp_solver/pnp_ransac.h"
#include "surface_codes/code_book.h"
#include "surface_codes/code_map.h"
#include "surface_codes/code_map_decoder.h"

#include <pushflow/assets.h>
#include <pushflow/testing/benchmark.h>
#include <sim/camera_renderer.h>
#include <sim/push_world.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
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
    "Per-call medians, one thread, one simulated 640 x 360 frame (a push's start, RoI from the true pose):\n"
    "pose_to_bbox (projection + crop), zebrapose (forward + decode on the RoI), pnp (RANSAC 150 and 25 hypotheses\n"
    "on zebrapose's pairs), cnn_detector (full-frame forward + decode + crop), and cnn_detector / pose_to_bbox.\n"
    "\n"
    "  --zebrapose CARD   code network card (default plugins/zebrapose/assets/zebrapose_small.model.pbtxt)\n"
    "  --detector CARD    detector card (default plugins/cnn_detector/assets/cnn_detector.model.pbtxt)\n"
    "  --fixtures         use the random-weights test fixtures (plugins/*/test_assets) for both networks\n"
    "  --iterations N     timed calls of each network (default 20; the cheap stages run more)\n"
    "  --confidence C     RANSAC early-termination confidence (default 1: every hypothesis runs)\n"
    "  --threshold-px T   RANSAC inlier threshold, px (default 8, as the vision graphs' pnp)\n"
    "  --save-frame PNG   also write the frame to PNG and its RoI to PNG.roi.png\n"
    "\n"
    "A missing default card falls back to its fixture with a message; a card named on the command line must load.\n"
    "Example: build/release/bin/perception_benchmark\n";

const std::string kZebraPoseShipped = "plugins/zebrapose/assets/zebrapose_small.model.pbtxt";
const std::string kZebraPoseFixture = "plugins/zebrapose/test_assets/tiny.model.pbtxt";
const std::string kDetectorShipped = "plugins/cnn_detector/assets/cnn_detector.model.pbtxt";
const std::string kDetectorFixture = "plugins/cnn_detector/test_assets/tiny_detector.model.pbtxt";

// Runs `work` once untimed (warm-up), then `calls` times timed (pushflow/testing/benchmark.h); false from `work`
// stops the timing with false.
bool time_stage(int calls, const std::function<bool()>& work, testing::Timing* timing) {
  bool ok = true;
  testing::BenchmarkOptions options;
  options.warmup = 1;
  options.iterations = calls;
  *timing = testing::time_calls(options, [&](int) { ok = ok && work(); });
  return ok;
}

bool fail(const Status& status, const std::string& what) {
  if (status.ok()) return false;
  std::fprintf(stderr, "perception_benchmark: %s: %s\n", what.c_str(), status.message().c_str());
  return true;
}

// The card to load: the one named, or the shipped one, or (missing, or --fixtures) the fixture. `*note` says which.
std::string pick_card(const std::string& named, const std::string& shipped, const std::string& fixture,
                      bool fixtures, const char* what, std::string* note) {
  std::string path;
  if (!named.empty()) {
    *note = "as named";
    return resolve_path(named, &path).ok() ? path : named;
  }
  if (!fixtures && resolve_path(shipped, &path).ok()) {
    *note = "shipped";
    return path;
  }
  if (!fixtures) {
    std::fprintf(stderr,
                 "perception_benchmark: no shipped %s model (%s); using the test fixture %s (random weights: a tiny "
                 "network's cost, not the trained model's). Pass --%s CARD once it is trained.\n",
                 what, shipped.c_str(), fixture.c_str(), what);
  }
  *note = "FIXTURE, random weights";
  return resolve_path(fixture, &path).ok() ? path : fixture;
}

}  // namespace

int main(int argc, char** argv) {
  std::string zebrapose_card_arg, detector_card_arg, save_path;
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
      zebrapose_card_arg = argv[++i];
    } else if (arg == "--detector" && i + 1 < argc) {
      detector_card_arg = argv[++i];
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
  cv::setNumThreads(1);  // every stage on one thread, as a node beside others

  // The frame: the simulated world's camera (640 x 360) at the start of a push, the robot in contact behind the box
  // (a seeded trial draw, as the pushing graphs start), so the networks see what they were trained on.
  std::unique_ptr<sim::PushWorld> world;
  if (fail(sim::PushWorld::create(sim::PushWorldConfig{}, &world), "simulated world")) return 1;
  world->reset(/*seed=*/7);
  std::unique_ptr<sim::CameraRenderer> renderer;
  sim::RenderedFrame rendered;
  if (fail(sim::CameraRenderer::create(*world, &renderer), "renderer")) return 1;
  if (fail(renderer->render(*world, {true, false, false}, &rendered), "render")) return 1;
  const cv::Mat frame = rendered.rgb;
  const sim::CameraIntrinsics k = world->intrinsics();
  const surface_codes::PinholeCamera camera{k.fx, k.fy, k.cx, k.cy, k.width_px, k.height_px};
  const Eigen::Isometry3d T_W_R = world->T_W_R(), T_R_C = world->T_R_C(), T_W_O = world->T_W_O();
  const Eigen::Vector3d half = world->config().box.size_m / 2;
  std::array<Eigen::Vector3d, 8> corners_O;
  for (int c = 0; c < 8; ++c) {
    corners_O[c] = {c & 1 ? half.x() : -half.x(), c & 2 ? half.y() : -half.y(), c & 4 ? half.z() : -half.z()};
  }

  // The networks.
  std::string zebrapose_note, detector_note;
  const std::string zebrapose_path =
      pick_card(zebrapose_card_arg, kZebraPoseShipped, kZebraPoseFixture, fixtures, "zebrapose", &zebrapose_note);
  const std::string detector_path =
      pick_card(detector_card_arg, kDetectorShipped, kDetectorFixture, fixtures, "detector", &detector_note);
  model_card::ModelCardFile zebrapose_card, detector_card;
  zebrapose::CodeNetShape code_shape;
  zebrapose::CodeNet code_net;
  surface_codes::CodeBook book;
  Status status = model_card::read_model_card(zebrapose_path, &zebrapose_card);
  if (status.ok()) status = zebrapose::code_net_shape_from_card(zebrapose_card, &code_shape);
  if (status.ok()) status = model_card::check_onnx_sha256(zebrapose_card);
  if (status.ok()) status = surface_codes::CodeBook::read(zebrapose_card.codes_path, &book);
  if (status.ok() && book.levels() < code_shape.code_bits) {
    status = StatusBuilder() << "the code book has " << book.levels() << " levels, the card " << code_shape.code_bits
                             << " bits";
  }
  if (status.ok()) status = code_net.load(zebrapose_card.onnx_path, code_shape, 2);
  if (fail(status, "zebrapose model " + zebrapose_path)) return 1;
  if (book.levels() > code_shape.code_bits) book = book.truncated(code_shape.code_bits);

  cnn_detector::DetectorShape detector_shape;
  cnn_detector::DetectorNet detector;
  status = model_card::read_model_card(detector_path, &detector_card);
  if (status.ok()) status = cnn_detector::detector_shape_from_card(detector_card, &detector_shape);
  if (status.ok()) status = model_card::check_onnx_sha256(detector_card);
  if (status.ok()) status = detector.load(detector_card.onnx_path, detector_shape, 2);
  if (fail(status, "detector model " + detector_path)) return 1;

  const int roi_size = code_shape.input_size;
  constexpr double kPadRatio = 1.5;

  // pose_to_bbox: the node's per-frame work, from the true pose.
  cv::Mat roi_image;
  surface_codes::RoiGeometry roi;
  testing::Timing projection;
  if (!time_stage(std::max(1000, 50 * iterations), [&] {
        const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
        std::array<Eigen::Vector3d, 8> corners_C;
        for (int c = 0; c < 8; ++c) corners_C[c] = T_C_O * corners_O[c];
        const pose_to_bbox::ProjectedBox projected = pose_to_bbox::project_box(corners_C, camera, 0.05);
        roi = pose_to_bbox::square_and_pad(projected.box, kPadRatio, roi_size);
        roi_image = pose_to_bbox::crop_roi(frame, roi, 0.0);
        return projected.visibility == pose_to_bbox::Visibility::kInFront;
      }, &projection)) {
    std::fprintf(stderr, "perception_benchmark: the box is not wholly in front of the camera\n");
    return 1;
  }

  if (!save_path.empty()) {
    cv::Mat bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(save_path, bgr);
    cv::cvtColor(roi_image, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite(save_path + ".roi.png", bgr);
  }

  // zebrapose: forward and decode, as the node does (mask logit > 0, bit logit > 0).
  msg::Correspondences pairs;
  testing::Timing codes;
  surface_codes::CodeMapDecodeOptions decode_options;
  decode_options.mask_threshold = 0.0f;
  decode_options.bit_threshold = 0.0f;
  if (!time_stage(iterations, [&] {
        cv::Mat logits;
        std::vector<cv::Mat> channels;
        Status s = code_net.run(roi_image, &logits);
        if (s.ok()) s = surface_codes::split_blob_channels(logits, &channels);
        if (s.ok()) s = surface_codes::decode_code_map(channels, roi, book, decode_options, &pairs);
        return !fail(s, "zebrapose");
      }, &codes)) {
    return 1;
  }

  // pnp on those pairs, no initial guess.
  pnp_solver::CorrespondenceSet points;
  for (const msg::Correspondence& c : pairs.pair()) points.add(c.u(), c.v(), c.x(), c.y(), c.z());
  const pnp_solver::PinholeCamera pnp_camera{k.fx, k.fy, k.cx, k.cy};
  pnp_solver::PnpRansac solver;
  struct PnpRun {
    int hypotheses;
    testing::Timing timing;
    pnp_solver::PnpResult result;
  };
  std::vector<PnpRun> pnp_runs = {{150, {}, {}}, {25, {}, {}}};
  for (PnpRun& run : pnp_runs) {
    pnp_solver::PnpOptions options;
    options.max_iterations = run.hypotheses;
    options.confidence = confidence;
    options.threshold_px = threshold_px;
    std::string error;
    if (!options.IsValid(&error)) {
      std::fprintf(stderr, "perception_benchmark: pnp options: %s\n", error.c_str());
      return 2;
    }
    time_stage(std::max(50, 5 * iterations), [&] {
      solver.solve(points, pnp_camera, options, nullptr, &run.result);
      return true;
    }, &run.timing);
  }

  // cnn_detector: the node's per-frame work on the full frame.
  const cnn_detector::Letterbox letterbox(frame.cols, frame.rows, detector_shape.input_width,
                                          detector_shape.input_height);
  cnn_detector::Detection detection;
  testing::Timing detecting;
  if (!time_stage(iterations, [&] {
        cv::Mat input, output;
        letterbox.apply(frame, &input);
        Status s = detector.run(input, &output);
        if (s.ok()) s = cnn_detector::decode_detection(output, &detection);
        if (fail(s, "cnn_detector")) return false;
        const surface_codes::RoiGeometry found =
            pose_to_bbox::square_and_pad(letterbox.to_frame(detection.box), kPadRatio, roi_size);
        const cv::Mat crop = pose_to_bbox::crop_roi(frame, found, 0.0);
        return !crop.empty();
      }, &detecting)) {
    return 1;
  }

  // The table.
  const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
  std::printf("frame %d x %d (simulated), box %.2f m from the camera, RoI %.1f px a side -> %d x %d, OpenCV threads %d\n",
              frame.cols, frame.rows, T_C_O.translation().norm(), roi.side_px(), roi_size, roi_size,
              cv::getNumThreads());
  std::printf("zebrapose model: '%s' (%s), %s\n", zebrapose_card.card.name().c_str(), zebrapose_path.c_str(),
              zebrapose_note.c_str());
  std::printf("detector model:  '%s' (%s), %s\n\n", detector_card.card.name().c_str(), detector_path.c_str(),
              detector_note.c_str());
  const testing::BenchmarkTable table({"stage (per call)", "mean ms", "median ms", "p99 ms", "calls", "result"});
  const auto row = [&table](const std::string& stage, const testing::Timing& t, const std::string& result) {
    table.row({stage, testing::cell(t.mean_ms), testing::cell(t.p50_ms), testing::cell(t.p99_ms),
               std::to_string(t.iterations), result});
  };
  row("pose_to_bbox (projection + crop)", projection, "RoI from the true pose");
  row("zebrapose (forward + decode on the RoI)", codes, std::to_string(pairs.pair_size()) + " pairs");
  for (const PnpRun& run : pnp_runs) {
    char result[160];
    if (run.result.ok()) {
      const Eigen::Vector3d dt = run.result.T_C_O.translation() - T_C_O.translation();
      std::snprintf(result, sizeof result, "%d hypotheses run, %d inliers, translation error %.1f mm",
                    run.result.iterations, run.result.num_inliers(), 1000 * dt.norm());
    } else {
      std::snprintf(result, sizeof result, "%d hypotheses run, no pose: %s", run.result.iterations,
                    pnp_solver::to_string(run.result.status));
    }
    row("pnp (RANSAC " + std::to_string(run.hypotheses) + " hypotheses + LM)", run.timing, result);
  }
  char detected[96];
  std::snprintf(detected, sizeof detected, "score %.2f", detection.score);
  row("cnn_detector (full-frame forward + decode + crop)", detecting, detected);
  std::printf("\nratio of medians, cnn_detector / pose_to_bbox: %.0f\n",
              detecting.p50_ms / projection.p50_ms);
  return 0;
}
