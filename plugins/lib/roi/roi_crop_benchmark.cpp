// Time per RoI of pose_to_bbox's per-frame work: frame chain (eq. 3), corner projection (eqs. 4-7), square, pad,
// crop and bilinear resize to 256 x 256. Three ways, measured in the same run on the same frames:
//   warp:    one cv::warpAffine (crop_roi_warp, the former path);
//   snapped: the square snapped to whole pixels, an integer crop and cv::resize INTER_LINEAR (tried, not kept: it
//            moves the RoI by up to half a pixel and is still ~0.1 ms here);
//   crop:    crop_roi, the separable 8-bit resampler pose_to_bbox uses.
// For each frame size, with the box in the frame and with it partly out of the frame, on one OpenCV thread and on
// OpenCV's default thread count. Prints medians and 99th percentiles, and the speed-up of crop's median over warp's.
//
//   build/<dir>/bin/roi_crop_benchmark [--iterations N]

#include "roi/roi_crop.h"
#include "roi/roi_projection.h"

#include <pushflow/testing/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace pushflow::roi;

namespace {

enum class Path { kWarp, kSnapped, kCrop };

// Idea (a): snap the square's edges and side to whole pixels and let cv::resize do an integer crop (a pad_value
// copy where the crop leaves the frame). Not exact at the crop's outer half pixel when upscaling (cv::resize clamps).
cv::Mat snapped_resize(const cv::Mat& image, const ImageBox& box, double pad_ratio, int size) {
  const double side = std::max(1.0, std::round(std::max(box.width(), box.height()) * pad_ratio));
  const cv::Rect rect(static_cast<int>(std::floor(0.5 * (box.u_min + box.u_max) - 0.5 * side + 1.0)),
                      static_cast<int>(std::floor(0.5 * (box.v_min + box.v_max) - 0.5 * side + 1.0)),
                      static_cast<int>(side), static_cast<int>(side));
  const cv::Rect frame(0, 0, image.cols, image.rows);
  cv::Mat source;
  if ((rect & frame) == rect) {
    source = image(rect);
  } else {
    source = cv::Mat(rect.size(), image.type(), cv::Scalar::all(0));
    const cv::Rect inside = rect & frame;
    if (!inside.empty()) image(inside).copyTo(source(inside - rect.tl()));
  }
  cv::Mat out;
  cv::resize(source, out, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
  return out;
}

struct Figures {
  double median_ms = 0, p99_ms = 0;
};

// The box 1.0 .. 1.5 m in front of the camera, moving a little every frame as a prediction would; `lateral_m`
// moves it sideways (1.3 m at 1.25 m puts the RoI partly past the left edge of the frame).
Figures run(Path path, int width, int height, int size, double lateral_m, int iterations, double* checksum) {
  const double fx = 260.8335 * width / 640.0;
  const pushflow::camera::PinholeCamera camera{fx, fx, width / 2.0, height / 2.0, width, height};
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, 0, 255);
  std::array<Eigen::Vector3d, 8> corners_O;
  for (int k = 0; k < 8; ++k) {
    corners_O[k] = {k & 1 ? 0.245 : -0.245, k & 2 ? 0.165 : -0.165, k & 4 ? 0.1825 : -0.1825};
  }
  const Eigen::Isometry3d T_R_C = Eigen::Translation3d(0.3, 0, 0.5) * Eigen::Isometry3d::Identity();

  pushflow::testing::BenchmarkOptions options;
  options.iterations = iterations;
  Eigen::Isometry3d T_W_R, T_W_O;
  const auto prepare = [&](int i) {
    const double phase = 0.01 * i;
    T_W_R = Eigen::Translation3d(0.001 * i, 0, 0) * Eigen::Isometry3d::Identity();
    T_W_O = Eigen::Translation3d(0.3 + lateral_m + 0.1 * std::sin(phase), 0.05, 0.5 + 1.25 + 0.25 * std::cos(phase)) *
            Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitY());
  };
  cv::Mat crop;
  const auto body = [&](int) {
    const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
    std::array<Eigen::Vector3d, 8> corners_C;
    for (int k = 0; k < 8; ++k) corners_C[k] = T_C_O * corners_O[k];
    const ProjectedBox projected = project_box(corners_C, camera, 0.05);
    if (path == Path::kWarp) {
      crop = crop_roi_warp(image, square_and_pad(projected.box, 1.5, size), 0.0);
    } else if (path == Path::kSnapped) {
      crop = snapped_resize(image, projected.box, 1.5, size);
    } else {
      crop = crop_roi(image, square_and_pad(projected.box, 1.5, size), 0.0);
    }
  };
  const pushflow::testing::Timing timing = pushflow::testing::time_calls(
      options, prepare, [&](int i) {
        body(i);
        *checksum += crop.at<cv::Vec3b>(size / 2, size / 2)[0];
      });
  return {timing.p50_ms, timing.p99_ms};
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = 2000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) {
      iterations = std::max(100, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: roi_crop_benchmark [--iterations N]\n");
      return 2;
    }
  }
  const int default_threads = cv::getNumThreads();
  double checksum = 0;
  std::printf("median / p99 per RoI, ms\n");
  const pushflow::testing::BenchmarkTable table(
      {"frame", "box", "threads", "warp", "snapped resize", "crop", "speed-up"});
  for (const int threads : {1, default_threads}) {
    cv::setNumThreads(threads);
    for (const auto& [width, height] : {std::pair{640, 360}, std::pair{1280, 720}}) {
      for (const double lateral_m : {0.0, -1.3}) {
        // Interleaved in halves, so a change of the machine's load hits every path alike.
        std::array<Figures, 3> f;
        for (int half = 0; half < 2; ++half) {
          for (const Path path : {Path::kWarp, Path::kSnapped, Path::kCrop}) {
            const Figures g = run(path, width, height, 256, lateral_m, iterations / 2, &checksum);
            Figures& sum = f[static_cast<int>(path)];
            sum.median_ms += 0.5 * g.median_ms;
            sum.p99_ms = std::max(sum.p99_ms, g.p99_ms);
          }
        }
        char frame[32];
        std::snprintf(frame, sizeof frame, "%dx%d", width, height);
        using pushflow::testing::cell;
        const auto pair = [](const Figures& g) { return cell(g.median_ms) + " / " + cell(g.p99_ms); };
        table.row({frame, lateral_m == 0.0 ? "in frame" : "partly out", std::to_string(threads), pair(f[0]),
                   pair(f[1]), pair(f[2]), cell(f[0].median_ms / f[2].median_ms, 1) + "x"});
      }
    }
    if (default_threads == 1) break;
  }
  std::printf("RoI 256 x 256 from an 8-bit RGB frame, %d calls per row and path, medians averaged over two "
              "interleaved halves (checksum %.0f)\n",
              iterations, checksum);
  return 0;
}
