// pnp_solver_benchmark: speed and accuracy of pushflow's RANSAC PnP against OpenCV's cv::solvePnPRansac on identical synthetic
// correspondences (a box of 0.49 x 0.33 x 0.365 m at 1-3 m, 0.5-1 px noise, 30% outliers by default).
//
//   pnp_solver_benchmark [--trials N] [--iterations K] [--confidence C] [--outliers R] [--seed S] [--no-refine]
//             [--cv-threads N] [--wall]
//
// Every method gets the same points, the same iteration cap, 2 px threshold and confidence. Timing includes
// turning OpenCV's point vectors into the solver's input, so both sides start from the same data. The "oracle" row
// is LM started at the true pose on the true inliers: the accuracy the noise allows.

#include "pnp_solver/pnp_ransac.h"
#include "pnp_solver/pose_refiner.h"
#include "pnp_solver/synthetic_scene.h"

#include <pushflow/testing/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace pushflow::pnp_solver;

namespace {

struct Sample {
  double time_ms, rot_deg, trans_mm;
  bool failed;
};

struct Method {
  std::string name;
  std::vector<Sample> samples;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[k];
}

// Times are CPU time of the process by default: on a shared machine a long call is preempted more often than a
// short one, which inflates wall-clock ratios. --wall switches to the steady clock.
bool g_wall_clock = false;
double now_ms() {
  return pushflow::testing::now_ms(g_wall_clock ? pushflow::testing::BenchmarkClock::kWall
                                                : pushflow::testing::BenchmarkClock::kProcessCpu);
}
double ms_since(double t0_ms) { return now_ms() - t0_ms; }

Sample evaluate(bool ok, const Eigen::Isometry3d& T, const Eigen::Isometry3d& truth, double ms) {
  if (!ok) return {ms, 0.0, 0.0, true};
  return {ms, rotation_error_deg(T, truth), 1000.0 * translation_error_m(T, truth), false};
}

Sample run_opencv(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image, const cv::Mat& K,
                  int iterations, double confidence, int flags, const Eigen::Isometry3d& truth) {
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const double t0 = now_ms();
  // OpenCV insists on confidence < 1; 1 - 1e-12 still lets it run about 100 of 150 hypotheses at 70% inliers.
  const double cv_confidence = std::min(confidence, 1.0 - 1e-12);
  bool ok = false;
  try {
    ok = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, iterations, 2.0f, cv_confidence,
                            inliers, flags);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "OpenCV: %s\n", e.what());
  }
  const double ms = ms_since(t0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (ok) {
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Eigen::Matrix3d Re;
    cv::cv2eigen(R, Re);
    T.linear() = Re;
    T.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  }
  return evaluate(ok, T, truth, ms);
}

// Speed-up two ways: the ratio of median times, and the median over trials of the per-trial ratio (the two solvers
// ran back to back on the same data, so a loaded machine slows both alike).
void print_row(const pushflow::testing::BenchmarkTable& table, const Method& m, const Method* reference) {
  std::vector<double> t, r, d;
  int failures = 0;
  for (const Sample& s : m.samples) {
    t.push_back(s.time_ms);
    if (s.failed) {
      ++failures;
      continue;
    }
    r.push_back(s.rot_deg);
    d.push_back(s.trans_mm);
  }
  const pushflow::testing::Timing timing = pushflow::testing::summarize(t);
  const double med_ms = timing.p50_ms;
  double ratio_of_medians = 0.0, median_ratio = 0.0;
  if (reference) {
    std::vector<double> ref_t, ratios;
    for (std::size_t i = 0; i < m.samples.size(); ++i) {
      ref_t.push_back(reference->samples[i].time_ms);
      ratios.push_back(reference->samples[i].time_ms / m.samples[i].time_ms);
    }
    ratio_of_medians = pushflow::testing::summarize(ref_t).p50_ms / med_ms;
    median_ratio = percentile(ratios, 0.5);
  }
  using pushflow::testing::cell;
  table.row({m.name, cell(timing.mean_ms), cell(med_ms), cell(timing.p99_ms), cell(ratio_of_medians, 1) + "x",
             cell(median_ratio, 1) + "x", cell(percentile(r, 0.5)), cell(percentile(r, 0.9)), cell(percentile(d, 0.5), 1),
             cell(percentile(d, 0.9), 1), std::to_string(failures)});
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 50, iterations = 150;
  double confidence = 0.99, outliers = 0.3;
  uint64_t seed = 1;
  bool refine = true;
  int cv_threads = 1;  // OpenCV's RANSAC is serial; extra pool threads would only add to the process CPU time
  for (int i = 1; i < argc; ++i) {
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "pnp_solver_benchmark: %s needs a value\n", flag);
        std::exit(2);
      }
      return argv[++i];
    };
    if (!std::strcmp(argv[i], "--trials")) trials = std::atoi(value("--trials"));
    else if (!std::strcmp(argv[i], "--iterations")) iterations = std::atoi(value("--iterations"));
    else if (!std::strcmp(argv[i], "--confidence")) confidence = std::atof(value("--confidence"));
    else if (!std::strcmp(argv[i], "--outliers")) outliers = std::atof(value("--outliers"));
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(value("--seed"), nullptr, 10);
    else if (!std::strcmp(argv[i], "--no-refine")) refine = false;
    else if (!std::strcmp(argv[i], "--cv-threads")) cv_threads = std::atoi(value("--cv-threads"));
    else if (!std::strcmp(argv[i], "--wall")) g_wall_clock = true;
    else {
      std::fprintf(stderr,
                   "usage: pnp_solver_benchmark [--trials N] [--iterations K] [--confidence C] [--outliers R] [--seed S] [--no-refine]\n"
                   "                 [--cv-threads N] [--wall]\n");
      return std::strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (trials < 1 || iterations < 1 || !(confidence > 0 && confidence <= 1) || !(outliers >= 0 && outliers < 1)) {
    std::fprintf(stderr, "pnp_solver_benchmark: trials, iterations >= 1, confidence in (0, 1], outliers in [0, 1)\n");
    return 2;
  }

  std::printf("pnp_solver_benchmark: %d trials, %d iterations, threshold 2 px, confidence %.3g, %.0f%% outliers, noise 0.5-1 px\n",
              trials, iterations, confidence, 100 * outliers);
  if (cv_threads >= 0) cv::setNumThreads(cv_threads);
  std::printf("OpenCV %s, %d threads; pushflow single-threaded; times are %s\n", CV_VERSION, cv::getNumThreads(),
              g_wall_clock ? "wall clock" : "process CPU time");
  for (int n : {2000, 8000}) {
    std::mt19937_64 rng(seed + n);
    Method ours{"pushflow P3P+LM", {}}, ours_all{"pushflow, all iterations", {}}, epnp{"OpenCV SOLVEPNP_EPNP", {}}, p3p{"OpenCV SOLVEPNP_P3P", {}},
        oracle{"oracle (LM from truth)", {}};
    PnpRansac solver;
    PnpResult result;
    CorrespondenceSet input;
    PnpOptions options;
    options.max_iterations = iterations;
    options.confidence = confidence;
    options.refine = refine;
    for (int trial = 0; trial < trials; ++trial) {
      SyntheticSceneSpec spec;
      spec.num_points = n;
      spec.outlier_ratio = outliers;
      spec.noise_px = std::uniform_real_distribution<double>(0.5, 1.0)(rng);
      const SyntheticScene scene = make_box_scene(spec, random_box_view(spec, rng), rng);
      std::vector<cv::Point3f> object(n);
      std::vector<cv::Point2f> image(n);
      for (int i = 0; i < n; ++i) {
        object[i] = cv::Point3f(scene.points.x_m[i], scene.points.y_m[i], scene.points.z_m[i]);
        image[i] = cv::Point2f(scene.points.u_px[i], scene.points.v_px[i]);
      }
      const cv::Mat K = (cv::Mat_<double>(3, 3) << spec.camera.fx, 0, spec.camera.cx, 0, spec.camera.fy,
                         spec.camera.cy, 0, 0, 1);

      options.seed = seed + trial;
      const double t0 = now_ms();
      input.clear();
      for (int i = 0; i < n; ++i) input.add(image[i].x, image[i].y, object[i].x, object[i].y, object[i].z);
      solver.solve(input, spec.camera, options, nullptr, &result);
      ours.samples.push_back(evaluate(result.ok(), result.T_C_O, scene.T_C_O, ms_since(t0)));

      // The same without early termination: every one of the iterations is scored.
      PnpOptions all_iterations = options;
      all_iterations.confidence = 1.0;
      const double t1 = now_ms();
      input.clear();
      for (int i = 0; i < n; ++i) input.add(image[i].x, image[i].y, object[i].x, object[i].y, object[i].z);
      solver.solve(input, spec.camera, all_iterations, nullptr, &result);
      ours_all.samples.push_back(evaluate(result.ok(), result.T_C_O, scene.T_C_O, ms_since(t1)));

      epnp.samples.push_back(run_opencv(object, image, K, iterations, confidence, cv::SOLVEPNP_EPNP, scene.T_C_O));
      p3p.samples.push_back(run_opencv(object, image, K, iterations, confidence, cv::SOLVEPNP_P3P, scene.T_C_O));

      CorrespondenceSet truth_inliers;
      for (int i = 0; i < n; ++i) {
        if (!scene.is_outlier[i]) truth_inliers.add(image[i].x, image[i].y, object[i].x, object[i].y, object[i].z);
      }
      Eigen::Matrix3d R = scene.T_C_O.linear();
      Eigen::Vector3d t = scene.T_C_O.translation();
      refine_pose_lm(spec.camera, truth_inliers.u_px.data(), truth_inliers.v_px.data(), truth_inliers.x_m.data(),
                     truth_inliers.y_m.data(), truth_inliers.z_m.data(), static_cast<int>(truth_inliers.size()), 20,
                     &R, &t);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = R;
      T.translation() = t;
      oracle.samples.push_back(evaluate(true, T, scene.T_C_O, 0.0));
    }
    std::printf("\n%d correspondences (speed-up vs OpenCV EPnP: ratio of medians, median of per-trial ratios)\n", n);
    const pushflow::testing::BenchmarkTable table({"method", "mean ms", "median ms", "p99 ms", "x medians", "x paired",
                                                   "rot50 deg", "rot90 deg", "t50 mm", "t90 mm", "fail"});
    print_row(table, ours, &epnp);
    print_row(table, ours_all, &epnp);
    print_row(table, epnp, &epnp);
    print_row(table, p3p, &epnp);
    print_row(table, oracle, nullptr);
  }
  return 0;
}
