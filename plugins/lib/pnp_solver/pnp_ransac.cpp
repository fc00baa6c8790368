#include "pnp_solver/pnp_ransac.h"

#include "configuration_check.h"
#include "fast_rng.h"
#include "inlier_scoring.h"
#include "pnp_solver/p3p.h"
#include "pnp_solver/pose_refiner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pushflow::pnp_solver {
namespace {

constexpr int kSampleSize = 4;  // 3 for P3P + 1 to choose among its solutions
constexpr int kMaxRefineRounds = 3;  // refine, re-collect inliers, refine again while the set changes

// Hypotheses needed to draw an all-inlier sample with probability `confidence` at inlier ratio w.
int needed_iterations(double confidence, double inlier_ratio, int max_iterations) {
  if (confidence >= 1.0) return max_iterations;
  const double p_good = std::pow(inlier_ratio, kSampleSize);
  if (p_good >= 1.0) return 1;
  if (p_good <= 0.0) return max_iterations;
  const double n = std::log(1.0 - confidence) / std::log(1.0 - p_good);
  return n >= max_iterations ? max_iterations : std::max(1, static_cast<int>(std::ceil(n)));
}

PnpStatus fail(PnpResult* result, PnpStatus status, std::string message) {
  result->status = status;
  result->message = std::move(message);
  result->inliers.clear();
  result->T_C_O = Eigen::Isometry3d::Identity();
  return status;
}

bool is_valid_pose(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 && R.determinant() > 0.0;
}

double squared_reprojection_error_px(const PinholeCamera& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                     const Eigen::Vector3d& p, double u, double v) {
  const Eigen::Vector3d q = R * p + t;
  if (!(q.z() > 0.0)) return std::numeric_limits<double>::infinity();
  const double du = cam.fx * q.x() / q.z() + cam.cx - u;
  const double dv = cam.fy * q.y() / q.z() + cam.cy - v;
  return du * du + dv * dv;
}

}  // namespace

bool PnpOptions::IsValid(std::string* error) const {
  std::ostringstream os;
  if (max_iterations < 1) os << "max_iterations must be >= 1 (got " << max_iterations << ")";
  else if (!(threshold_px > 0.0) || !std::isfinite(threshold_px))
    os << "threshold_px must be a positive number (got " << threshold_px << ")";
  else if (!(confidence > 0.0 && confidence <= 1.0)) os << "confidence must be in (0, 1] (got " << confidence << ")";
  else if (min_correspondences < 6) os << "min_correspondences must be >= 6 (got " << min_correspondences << ")";
  else if (min_inliers < 4) os << "min_inliers must be >= 4 (got " << min_inliers << ")";
  else if (refine_iterations < 0) os << "refine_iterations must be >= 0 (got " << refine_iterations << ")";
  else return true;
  if (error) *error = os.str();
  return false;
}

const char* to_string(PnpStatus status) {
  switch (status) {
    case PnpStatus::kOk: return "ok";
    case PnpStatus::kInvalidInput: return "invalid input";
    case PnpStatus::kTooFewCorrespondences: return "too few correspondences";
    case PnpStatus::kNonFiniteInput: return "non-finite input";
    case PnpStatus::kDegenerateConfiguration: return "degenerate configuration";
    case PnpStatus::kNoConsensus: return "no consensus";
  }
  return "unknown";
}

namespace {

// Everything that can be wrong with the input before any work is done; kOk (and *message untouched) otherwise.
PnpStatus check_input(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
                      const Eigen::Isometry3d* initial_guess, std::string* message) {
  std::string reason;
  if (!options.IsValid(&reason)) {
    *message = "options: " + reason;
    return PnpStatus::kInvalidInput;
  }
  if (!(camera.fx > 0.0 && camera.fy > 0.0 && std::isfinite(camera.fx) && std::isfinite(camera.fy) &&
        std::isfinite(camera.cx) && std::isfinite(camera.cy))) {
    std::ostringstream os;
    os << "camera intrinsics must be finite with fx, fy > 0 (got fx=" << camera.fx << " fy=" << camera.fy
       << " cx=" << camera.cx << " cy=" << camera.cy << ")";
    *message = os.str();
    return PnpStatus::kInvalidInput;
  }
  if (initial_guess && !is_valid_pose(*initial_guess)) {
    *message = "the initial guess is not a finite rigid transform";
    return PnpStatus::kInvalidInput;
  }
  const int n = static_cast<int>(points.size());
  if (n < options.min_correspondences) {
    std::ostringstream os;
    os << n << " correspondences, at least " << options.min_correspondences << " needed";
    *message = os.str();
    return PnpStatus::kTooFewCorrespondences;
  }
  if (!all_finite(points, message)) return PnpStatus::kNonFiniteInput;
  if (!is_well_conditioned(points, message)) return PnpStatus::kDegenerateConfiguration;
  return PnpStatus::kOk;
}

// Draws kSampleSize distinct indices in [0, n).
void draw_sample(FastRng* rng, int n, int sample[kSampleSize]) {
  for (int k = 0; k < kSampleSize; ++k) {
    do {
      sample[k] = static_cast<int>(rng->below(static_cast<uint32_t>(n)));
    } while (std::find(sample, sample + k, sample[k]) != sample + k);
  }
}

}  // namespace

PnpStatus PnpRansac::solve(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
                           const Eigen::Isometry3d* initial_guess, PnpResult* result) {
  result->rms_px = 0.0;
  result->iterations = 0;
  result->initial_guess_was_best = false;
  std::string message;
  const PnpStatus input_status = check_input(points, camera, options, initial_guess, &message);
  if (input_status != PnpStatus::kOk) return fail(result, input_status, std::move(message));

  prepare_scoring(points, camera);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const int best_count = search(points, camera, options, initial_guess, result, &R, &t);
  if (best_count < options.min_inliers) {
    std::ostringstream os;
    os << "the best of " << result->iterations << " hypotheses explains " << std::max(best_count, 0) << " of "
       << points.size() << " correspondences within " << options.threshold_px << " px, at least "
       << options.min_inliers << " needed";
    return fail(result, PnpStatus::kNoConsensus, os.str());
  }

  collect_inliers(scoring_points(), make_scoring_pose(R, t, camera.fx, camera.fy), threshold_sq_, &result->inliers);
  if (options.refine) {
    refine_and_regate(points, camera, options, &R, &t, &result->inliers);
    if (result->num_inliers() < options.min_inliers) {
      std::ostringstream os;
      os << "refinement left " << result->num_inliers() << " inliers, at least " << options.min_inliers << " needed";
      return fail(result, PnpStatus::kNoConsensus, os.str());
    }
  }

  double sum_sq = 0.0;
  for (int i : result->inliers) {
    sum_sq += squared_reprojection_error_px(camera, R, t, Eigen::Vector3d(points.x_m[i], points.y_m[i], points.z_m[i]),
                                            points.u_px[i], points.v_px[i]);
  }
  result->rms_px = std::sqrt(sum_sq / result->num_inliers());
  result->T_C_O.setIdentity();
  result->T_C_O.linear() = R;
  result->T_C_O.translation() = t;
  result->status = PnpStatus::kOk;
  result->message.clear();
  return PnpStatus::kOk;
}

void PnpRansac::prepare_scoring(const CorrespondenceSet& points, const PinholeCamera& camera) {
  const int n = static_cast<int>(points.size());
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  u_centered_.resize(n);
  v_centered_.resize(n);
  for (int i = 0; i < n; ++i) {
    x_[i] = static_cast<float>(points.x_m[i]);
    y_[i] = static_cast<float>(points.y_m[i]);
    z_[i] = static_cast<float>(points.z_m[i]);
    u_centered_[i] = static_cast<float>(points.u_px[i] - camera.cx);
    v_centered_[i] = static_cast<float>(points.v_px[i] - camera.cy);
  }
}

ScoringPoints PnpRansac::scoring_points() const {
  return ScoringPoints{x_.data(), y_.data(), z_.data(), u_centered_.data(), v_centered_.data(),
                       static_cast<int>(x_.size())};
}

int PnpRansac::search(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
                      const Eigen::Isometry3d* initial_guess, PnpResult* result, Eigen::Matrix3d* best_R,
                      Eigen::Vector3d* best_t) {
  const int n = static_cast<int>(points.size());
  const ScoringPoints scoring = scoring_points();
  threshold_sq_ = static_cast<float>(options.threshold_px * options.threshold_px);
  int best_count = -1;
  int iteration_limit = options.max_iterations;
  int iterations = 0;
  // Scores a hypothesis; a new best also tightens the iteration limit.
  auto consider = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    const int count = count_inliers(scoring, make_scoring_pose(R, t, camera.fx, camera.fy), threshold_sq_, best_count);
    if (count <= best_count) return false;
    best_count = count;
    *best_R = R;
    *best_t = t;
    iteration_limit = needed_iterations(options.confidence, static_cast<double>(count) / n, options.max_iterations);
    return true;
  };

  if (initial_guess) {
    ++iterations;
    consider(initial_guess->linear(), initial_guess->translation());
    result->initial_guess_was_best = true;
  }
  FastRng rng(options.seed);
  std::array<Eigen::Vector3d, 3> bearings, object;
  std::array<P3pPose, 4> solutions;
  const double threshold_sq = options.threshold_px * options.threshold_px;
  while (iterations < iteration_limit) {
    ++iterations;
    int sample[kSampleSize];
    draw_sample(&rng, n, sample);
    for (int k = 0; k < 3; ++k) {
      const int i = sample[k];
      bearings[k] = Eigen::Vector3d((points.u_px[i] - camera.cx) / camera.fx, (points.v_px[i] - camera.cy) / camera.fy,
                                    1.0)
                        .normalized();
      object[k] = Eigen::Vector3d(points.x_m[i], points.y_m[i], points.z_m[i]);
    }
    const int num_solutions = solve_p3p(bearings, object, &solutions);
    // The fourth point picks the solution; none within the threshold means the sample held an outlier.
    const int check = sample[3];
    const Eigen::Vector3d check_point(points.x_m[check], points.y_m[check], points.z_m[check]);
    int chosen = -1;
    double chosen_error = threshold_sq;
    for (int s = 0; s < num_solutions; ++s) {
      const double e = squared_reprojection_error_px(camera, solutions[s].R_C_O, solutions[s].t_C_O, check_point,
                                                     points.u_px[check], points.v_px[check]);
      if (e < chosen_error) {
        chosen_error = e;
        chosen = s;
      }
    }
    if (chosen >= 0 && consider(solutions[chosen].R_C_O, solutions[chosen].t_C_O)) {
      result->initial_guess_was_best = false;
    }
  }
  result->iterations = iterations;
  return best_count;
}

void PnpRansac::refine_and_regate(const CorrespondenceSet& points, const PinholeCamera& camera,
                                  const PnpOptions& options, Eigen::Matrix3d* R, Eigen::Vector3d* t,
                                  std::vector<int>* inliers) {
  for (int round = 0; round < kMaxRefineRounds; ++round) {
    const int m = static_cast<int>(inliers->size());
    in_u_.resize(m);
    in_v_.resize(m);
    in_x_.resize(m);
    in_y_.resize(m);
    in_z_.resize(m);
    for (int k = 0; k < m; ++k) {
      const int i = (*inliers)[k];
      in_u_[k] = points.u_px[i];
      in_v_[k] = points.v_px[i];
      in_x_[k] = points.x_m[i];
      in_y_[k] = points.y_m[i];
      in_z_[k] = points.z_m[i];
    }
    refine_pose_lm(camera, in_u_.data(), in_v_.data(), in_x_.data(), in_y_.data(), in_z_.data(), m,
                   options.refine_iterations, R, t);
    previous_inliers_ = *inliers;
    collect_inliers(scoring_points(), make_scoring_pose(*R, *t, camera.fx, camera.fy), threshold_sq_, inliers);
    if (*inliers == previous_inliers_) break;
  }
}

}  // namespace pushflow::pnp_solver
