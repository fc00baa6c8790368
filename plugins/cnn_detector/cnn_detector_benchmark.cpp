// The full-frame detector's time per frame against pose_to_bbox's, in one run, on one thread, on the same 640 x 360
// frame: the cost the prediction-based RoI saves (the thesis assumed 55 ms for FCOS and measured 0.6-1.2 ms for its
// projection).
//
//   build/<dir>/bin/cnn_detector_benchmark [--model fixture|shipped|<card>] [--iterations N]
//
// --model fixture (default): the random-weights test fixture (a tiny network: a lower bound, not a detector's cost);
// shipped: plugins/cnn_detector/assets/cnn_detector.model.pbtxt (fails if none is shipped); or a card's path.
// Prints the medians (and p90) of: the detector's whole per-frame work (letterbox, forward, decode, square, pad,
// crop), its forward pass alone, and pose_to_bbox's (frame chain, projection, square, pad, crop), and the ratio.

#include "detection_decoder.h"
#include "detector_net.h"
#include "letterbox.h"
#include "roi_crop.h"
#include "roi_projection.h"

#include "model_card/model_card.h"
#include "surface_codes/asset_path.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace pushflow;
using namespace pushflow::cnn_detector;

namespace {

constexpr int kFrameWidth = 640, kFrameHeight = 360, kRoiSize = 256;
constexpr double kPadRatio = 1.5;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Figures {
  double median = 0, p90 = 0;
};
Figures figures(std::vector<double> times_ms) {
  std::sort(times_ms.begin(), times_ms.end());
  return {times_ms[times_ms.size() / 2], times_ms[times_ms.size() * 9 / 10]};
}

// pose_to_bbox's per-frame work, as pose_to_bbox_benchmark times it: a box 1.0 .. 1.5 m in front of the camera,
// moving a little every frame as a prediction would.
std::vector<double> time_pose_to_bbox(const cv::Mat& frame, int iterations, double* checksum) {
  const double fx = 260.8335 * kFrameWidth / 640.0;
  const surface_codes::PinholeCamera camera{fx, fx, kFrameWidth / 2.0, kFrameHeight / 2.0, kFrameWidth,
                                            kFrameHeight};
  std::array<Eigen::Vector3d, 8> corners_O;
  for (int k = 0; k < 8; ++k) {
    corners_O[k] = {k & 1 ? 0.245 : -0.245, k & 2 ? 0.165 : -0.165, k & 4 ? 0.1825 : -0.1825};
  }
  const Eigen::Isometry3d T_R_C = Eigen::Translation3d(0.3, 0, 0.5) * Eigen::Isometry3d::Identity();
  std::vector<double> times_ms;
  for (int i = 0; i < iterations; ++i) {
    const double phase = 0.01 * i;
    const Eigen::Isometry3d T_W_R = Eigen::Translation3d(0.001 * i, 0, 0) * Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d T_W_O =
        Eigen::Translation3d(0.3 + 0.1 * std::sin(phase), 0.05, 1.75 + 0.25 * std::cos(phase)) *
        Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitY());
    const Clock::time_point start = Clock::now();
    const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
    std::array<Eigen::Vector3d, 8> corners_C;
    for (int k = 0; k < 8; ++k) corners_C[k] = T_C_O * corners_O[k];
    const pose_to_bbox::ProjectedBox projected = pose_to_bbox::project_box(corners_C, camera, 0.05);
    const surface_codes::RoiGeometry roi = pose_to_bbox::square_and_pad(projected.box, kPadRatio, kRoiSize);
    const cv::Mat crop = pose_to_bbox::crop_roi(frame, roi, 0.0);
    times_ms.push_back(ms_since(start));
    *checksum += crop.at<cv::Vec3b>(kRoiSize / 2, kRoiSize / 2)[0];
  }
  return times_ms;
}

// The detector's per-frame work, and its forward pass alone, as the node does it.
bool time_detector(DetectorNet& net, const cv::Mat& frame, int iterations, std::vector<double>* frame_ms,
                   std::vector<double>* forward_ms, double* checksum) {
  const Letterbox letterbox(frame.cols, frame.rows, net.shape().input_width, net.shape().input_height);
  cv::Mat input, output;
  for (int i = 0; i < iterations; ++i) {
    const Clock::time_point start = Clock::now();
    letterbox.apply(frame, &input);
    const Clock::time_point forward_start = Clock::now();
    Status status = net.run(input, &output);
    forward_ms->push_back(ms_since(forward_start));
    Detection detection;
    if (status.ok()) status = decode_detection(output, &detection);
    if (!status.ok()) {
      std::fprintf(stderr, "%s\n", status.message().c_str());
      return false;
    }
    const surface_codes::RoiGeometry roi =
        pose_to_bbox::square_and_pad(letterbox.to_frame(detection.box), kPadRatio, kRoiSize);
    const cv::Mat crop = pose_to_bbox::crop_roi(frame, roi, 0.0);
    frame_ms->push_back(ms_since(start));
    *checksum += crop.at<cv::Vec3b>(kRoiSize / 2, kRoiSize / 2)[0] + detection.score;
  }
  return true;
}

int usage(const char* why) {
  std::fprintf(stderr, "%s\nusage: cnn_detector_benchmark [--model fixture|shipped|<card>] [--iterations N]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model = "fixture";
  int iterations = 200;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--model") && i + 1 < argc) {
      model = argv[++i];
    } else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) {
      iterations = std::atoi(argv[++i]);
      if (iterations < 10) return usage("--iterations must be at least 10");
    } else {
      return usage((std::string("unknown argument ") + argv[i]).c_str());
    }
  }
  const std::string source = PUSHFLOW_SOURCE_DIR;
  const std::string card_path =
      model == "fixture"   ? source + "/plugins/cnn_detector/test_assets/tiny_detector.model.pbtxt"
      : model == "shipped" ? source + "/plugins/cnn_detector/assets/cnn_detector.model.pbtxt"
                           : surface_codes::resolve_asset_path(model);

  cv::setNumThreads(1);  // the figure for one core, as a node would run beside others
  model_card::ModelCardFile card;
  DetectorShape shape;
  DetectorNet net;
  Status status = model_card::read_model_card(card_path, &card);
  if (status.ok()) status = detector_shape_from_card(card, &shape);
  if (status.ok()) status = model_card::check_onnx_sha256(card);
  if (status.ok()) status = net.load(card.onnx_path, shape, 3);
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    return 1;
  }

  cv::Mat frame(kFrameHeight, kFrameWidth, CV_8UC3);
  cv::randu(frame, 0, 255);
  double checksum = 0;
  std::vector<double> detector_ms, forward_ms;
  if (!time_detector(net, frame, iterations, &detector_ms, &forward_ms, &checksum)) return 1;
  const std::vector<double> projection_ms = time_pose_to_bbox(frame, std::max(iterations, 2000), &checksum);

  const Figures detector = figures(detector_ms), forward = figures(forward_ms), projection = figures(projection_ms);
  std::printf("model '%s' (%s), %d x %d input, frame %d x %d, RoI %d, 1 thread\n", card.card.name().c_str(),
              card.onnx_path.c_str(), shape.input_width, shape.input_height, kFrameWidth, kFrameHeight, kRoiSize);
  std::printf("cnn_detector per frame (letterbox, forward, decode, crop): median %.3f ms, p90 %.3f ms over %zu\n",
              detector.median, detector.p90, detector_ms.size());
  std::printf("  of which the forward pass:                            median %.3f ms, p90 %.3f ms\n",
              forward.median, forward.p90);
  std::printf("pose_to_bbox per frame (projection, crop):               median %.3f ms, p90 %.3f ms over %zu\n",
              projection.median, projection.p90, projection_ms.size());
  std::printf("ratio of medians, cnn_detector / pose_to_bbox: %.1f (checksum %.1f)\n",
              detector.median / projection.median, checksum);
  return 0;
}
