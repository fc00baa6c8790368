#pragma once
// RANSAC PnP for a calibrated pinhole camera: P3P hypotheses from 4-point samples (3 to solve, the 4th to pick
// among up to four solutions), inlier counting with early termination, then Levenberg-Marquardt refinement on the
// inliers.
//
// Why P3P and not EPnP in the loop: a 4-point sample is all-inlier with probability 0.7^4 = 0.24 at 30% outliers
// against 0.7^5 = 0.17 for EPnP's 5-point samples, so fewer hypotheses reach a given confidence, and one P3P solve
// costs about a microsecond, less than an EPnP solve. The accuracy comes from the final LM on all inliers, not
// from the minimal solver.
//
// Usage:
//   PnpRansac solver;                     // owns its scratch buffers: reuse it to avoid allocations
//   PnpResult result;
//   solver.solve(correspondences, camera, options, /*initial_guess=*/nullptr, &result);
//   if (result.ok()) use(result.T_C_O);

#include "pnp_solver/correspondence_set.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pushflow::pnp_solver {

struct ScoringPoints;  // inlier_scoring.h

struct PnpOptions {
  int max_iterations = 150;      // RANSAC hypotheses at most (the initial guess, if any, counts as one)
  double threshold_px = 2.0;     // reprojection error below which a correspondence is an inlier
  // Stop early once the best hypothesis gives this probability of having drawn an all-inlier sample. 1 disables
  // early termination (exactly max_iterations hypotheses).
  double confidence = 0.99;
  int min_correspondences = 6;   // fewer input pairs -> kTooFewCorrespondences (at least 6, which is also the floor)
  int min_inliers = 6;           // fewer inliers at the best hypothesis -> kNoConsensus
  bool refine = true;            // LM on the inliers after RANSAC
  int refine_iterations = 20;    // LM steps at most per refinement round
  uint64_t seed = 0x5eed;        // the sampler is re-seeded with this on every solve(), so results are reproducible

  // False (with a message naming the field) when a value is outside its range.
  bool IsValid(std::string* error) const;
};

enum class PnpStatus {
  kOk,
  kInvalidInput,            // options or intrinsics out of range, or a malformed initial guess
  kTooFewCorrespondences,   // fewer than min_correspondences pairs
  kNonFiniteInput,          // a NaN or infinity in the correspondences
  kDegenerateConfiguration, // coincident or collinear object points, or image points on a line
  kNoConsensus,             // no hypothesis reached min_inliers
};
const char* to_string(PnpStatus status);

struct PnpResult {
  PnpStatus status = PnpStatus::kInvalidInput;
  std::string message;                         // why, when not ok
  Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();  // valid only when ok()
  std::vector<int> inliers;                    // indices into the input set, ascending (empty when not ok)
  double rms_px = 0.0;                         // reprojection RMS over the inliers at T_C_O
  int iterations = 0;                          // hypotheses scored, the initial guess included
  bool initial_guess_was_best = false;         // the guess beat every sampled hypothesis (before refinement)

  bool ok() const { return status == PnpStatus::kOk; }
  int num_inliers() const { return static_cast<int>(inliers.size()); }
};

class PnpRansac {
 public:
  // Inputs:
  //   points: the correspondences (pixels <-> object metres). camera: intrinsics (fx, fy > 0).
  //   options: see PnpOptions. initial_guess: T_C_O to score first and use as the starting hypothesis; null for none.
  // Outputs:
  //   *result is fully overwritten. On failure it carries the status and a message and no pose or inliers.
  // Returns result->status.
  PnpStatus solve(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
                  const Eigen::Isometry3d* initial_guess, PnpResult* result);

 private:
  // Fills the single-precision scoring copies.
  void prepare_scoring(const CorrespondenceSet& points, const PinholeCamera& camera);
  ScoringPoints scoring_points() const;
  // The RANSAC loop: returns the best inlier count (-1 when no hypothesis was scored) and its pose.
  int search(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
             const Eigen::Isometry3d* initial_guess, PnpResult* result, Eigen::Matrix3d* best_R,
             Eigen::Vector3d* best_t);
  // LM on the inliers, re-gating and refining again while the inlier set changes.
  void refine_and_regate(const CorrespondenceSet& points, const PinholeCamera& camera, const PnpOptions& options,
                         Eigen::Matrix3d* R, Eigen::Vector3d* t, std::vector<int>* inliers);

  float threshold_sq_ = 0.0f;
  // Scratch, reused across calls: single-precision copies for scoring and the gathered inliers for LM.
  std::vector<float> x_, y_, z_, u_centered_, v_centered_;
  std::vector<double> in_u_, in_v_, in_x_, in_y_, in_z_;
  std::vector<int> previous_inliers_;
};

}  // namespace pushflow::pnp_solver
