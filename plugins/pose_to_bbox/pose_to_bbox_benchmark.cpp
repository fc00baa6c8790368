// Time per RoI of pose_to_bbox's per-frame work: frame chain (eq. 3), corner projection (eqs. 4-7), square, pad,
// crop and bilinear resize. Prints median and 99th percentile per image size.
//
//   build/<dir>/bin/pose_to_bbox_benchmark

#include "roi_crop.h"
#include "roi_projection.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

using namespace pushflow::pose_to_bbox;

namespace {

void run(int width, int height, int size, int iterations) {
  // The box 1.0 .. 1.5 m in front of the camera, moving a little every frame as a prediction would.
  const double fx = 260.8335 * width / 640.0;
  const surface_codes::PinholeCamera camera{fx, fx, width / 2.0, height / 2.0, width, height};
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, 0, 255);
  std::array<Eigen::Vector3d, 8> corners_O;
  for (int k = 0; k < 8; ++k) {
    corners_O[k] = {k & 1 ? 0.245 : -0.245, k & 2 ? 0.165 : -0.165, k & 4 ? 0.1825 : -0.1825};
  }
  const Eigen::Isometry3d T_R_C = Eigen::Translation3d(0.3, 0, 0.5) * Eigen::Isometry3d::Identity();

  std::vector<double> times_ms;
  double checksum = 0;
  for (int i = 0; i < iterations; ++i) {
    const double phase = 0.01 * i;
    const Eigen::Isometry3d T_W_R = Eigen::Translation3d(0.001 * i, 0, 0) * Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d T_W_O =
        Eigen::Translation3d(0.3 + 0.1 * std::sin(phase), 0.05, 0.5 + 1.25 + 0.25 * std::cos(phase)) *
                                    Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitY());
    const auto start = std::chrono::steady_clock::now();
    const Eigen::Isometry3d T_C_O = T_R_C.inverse() * T_W_R.inverse() * T_W_O;
    std::array<Eigen::Vector3d, 8> corners_C;
    for (int k = 0; k < 8; ++k) corners_C[k] = T_C_O * corners_O[k];
    const ProjectedBox projected = project_box(corners_C, camera, 0.05);
    const surface_codes::RoiGeometry roi = square_and_pad(projected.box, 1.5, size);
    const cv::Mat crop = crop_roi(image, roi, 0.0);
    const auto stop = std::chrono::steady_clock::now();
    checksum += crop.at<cv::Vec3b>(size / 2, size / 2)[0];
    times_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
  }
  std::sort(times_ms.begin(), times_ms.end());
  std::printf("pose_to_bbox %dx%d -> %dx%d: median %.3f ms, p99 %.3f ms per RoI over %d calls (checksum %.0f)\n",
              width, height, size, size, times_ms[times_ms.size() / 2], times_ms[times_ms.size() * 99 / 100],
              iterations, checksum);
}

}  // namespace

int main() {
  cv::setNumThreads(1);  // the figure for one core, as a node would run beside others
  run(640, 360, 256, 2000);
  run(1280, 720, 256, 2000);
  return 0;
}
