#include "pnp_solver/p3p.h"
#include "pnp_solver/pnp_ransac.h"
#include "pnp_solver/pose_refiner.h"
#include "pnp_solver/synthetic_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace pushflow::pnp_solver {
namespace {

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double angle_rad, double offset_m) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * T.linear();
  out.translation() += offset_m * Eigen::Vector3d(1, -1, 1).normalized();
  return out;
}

// A plain loop: Eigen's 16-double reductions trip a false -Wmaybe-uninitialized in GCC 12's AVX-512 headers.
double max_abs_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  double m = 0.0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(a.matrix()(r, c) - b.matrix()(r, c)));
  return m;
}

SyntheticScene default_scene(uint64_t seed, int n = 2000, double outliers = 0.3, double noise_px = 1.0) {
  std::mt19937_64 rng(seed);
  SyntheticSceneSpec spec;
  spec.num_points = n;
  spec.outlier_ratio = outliers;
  spec.noise_px = noise_px;
  return make_box_scene(spec, random_box_view(spec, rng), rng);
}

const PinholeCamera kCamera = SyntheticSceneSpec().camera;

// ---- P3P --------------------------------------------------------------------------------------------------------

TEST(P3p, OneOfTheSolutionsIsTheTruePose) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int found = 0;
  const int trials = 500;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d t(0.3 * u(rng), 0.3 * u(rng), 2.0 + u(rng));
    std::array<Eigen::Vector3d, 3> object, bearings;
    for (int k = 0; k < 3; ++k) {
      object[k] = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      bearings[k] = (R * object[k] + t).normalized();
    }
    std::array<P3pPose, 4> poses;
    const int n = solve_p3p(bearings, object, &poses);
    ASSERT_LE(n, 4);
    for (int s = 0; s < n; ++s) {
      if ((poses[s].R_C_O - R).norm() < 1e-6 && (poses[s].t_C_O - t).norm() < 1e-6) {
        ++found;
        break;
      }
    }
  }
  // Random triangles include a few slivers seen nearly edge-on; nearly all must be solved exactly.
  EXPECT_GE(found, trials * 99 / 100);
}

TEST(P3p, EverySolutionReprojectsTheThreePoints) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d t(0.1 * u(rng), 0.1 * u(rng), 1.5 + 0.5 * u(rng));
    std::array<Eigen::Vector3d, 3> object, bearings;
    for (int k = 0; k < 3; ++k) {
      object[k] = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      bearings[k] = (R * object[k] + t).normalized();
    }
    std::array<P3pPose, 4> poses;
    const int n = solve_p3p(bearings, object, &poses);
    for (int s = 0; s < n; ++s) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = poses[s].R_C_O * object[k] + poses[s].t_C_O;
        EXPECT_GT(p.z(), 0.0);
        EXPECT_LT((p.normalized() - bearings[k]).norm(), 1e-7);
      }
      EXPECT_NEAR(poses[s].R_C_O.determinant(), 1.0, 1e-9);
    }
  }
}

TEST(P3p, CollinearPointsHaveNoSolution) {
  const std::array<Eigen::Vector3d, 3> object = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0),
                                                 Eigen::Vector3d(0.2, 0, 0)};
  std::array<Eigen::Vector3d, 3> bearings;
  for (int k = 0; k < 3; ++k) bearings[k] = (object[k] + Eigen::Vector3d(0, 0, 2)).normalized();
  std::array<P3pPose, 4> poses;
  EXPECT_EQ(solve_p3p(bearings, object, &poses), 0);
}

// ---- LM refinement ----------------------------------------------------------------------------------------------

TEST(PoseRefiner, ConvergesQuadraticallyOnExactData) {
  const SyntheticScene scene = default_scene(3, 500, 0.0, 0.0);
  Eigen::Isometry3d start = perturbed(scene.T_C_O, 0.05, 0.05);
  Eigen::Matrix3d R = start.linear();
  Eigen::Vector3d t = start.translation();
  const CorrespondenceSet& p = scene.points;
  const RefineStats stats = refine_pose_lm(kCamera, p.u_px.data(), p.v_px.data(), p.x_m.data(), p.y_m.data(),
                                           p.z_m.data(), static_cast<int>(p.size()), 20, &R, &t);
  EXPECT_TRUE(stats.converged);
  EXPECT_LE(stats.iterations, 8);  // a wrong Jacobian would crawl, not converge in a handful of steps
  EXPECT_LT(stats.rms_px, 1e-6);
  EXPECT_LT((R - scene.T_C_O.linear()).norm(), 1e-8);
  EXPECT_LT((t - scene.T_C_O.translation()).norm(), 1e-8);
}

TEST(PoseRefiner, ReportsInfiniteCostForPointsBehindTheCamera) {
  const SyntheticScene scene = default_scene(4, 100, 0.0, 0.0);
  Eigen::Matrix3d R = scene.T_C_O.linear();
  Eigen::Vector3d t = -scene.T_C_O.translation();  // the object is now behind the camera
  const Eigen::Vector3d t_before = t;
  const CorrespondenceSet& p = scene.points;
  const RefineStats stats = refine_pose_lm(kCamera, p.u_px.data(), p.v_px.data(), p.x_m.data(), p.y_m.data(),
                                           p.z_m.data(), static_cast<int>(p.size()), 20, &R, &t);
  EXPECT_TRUE(std::isinf(stats.rms_px));
  EXPECT_EQ(t, t_before);
}

// ---- RANSAC -----------------------------------------------------------------------------------------------------

TEST(PnpRansac, RecoversThePoseFromNoisyDataWithOutliers) {
  PnpRansac solver;
  for (uint64_t seed = 10; seed < 20; ++seed) {
    const SyntheticScene scene = default_scene(seed);
    PnpResult result;
    ASSERT_EQ(solver.solve(scene.points, kCamera, PnpOptions(), nullptr, &result), PnpStatus::kOk) << result.message;
    // The accuracy the noise allows: LM from the true pose on the true inliers.
    CorrespondenceSet good;
    for (std::size_t i = 0; i < scene.points.size(); ++i) {
      if (scene.is_outlier[i]) continue;
      good.add(scene.points.u_px[i], scene.points.v_px[i], scene.points.x_m[i], scene.points.y_m[i], scene.points.z_m[i]);
    }
    Eigen::Isometry3d best = scene.T_C_O;
    Eigen::Matrix3d R = best.linear();
    Eigen::Vector3d t = best.translation();
    refine_pose_lm(kCamera, good.u_px.data(), good.v_px.data(), good.x_m.data(), good.y_m.data(), good.z_m.data(),
                   static_cast<int>(good.size()), 20, &R, &t);
    best.linear() = R;
    best.translation() = t;
    // Within a few tenths of a degree and millimetres of it (the 2 px gate truncates the noise and drops 14% of
    // the good points, so it cannot match it exactly).
    EXPECT_LT(rotation_error_deg(result.T_C_O, scene.T_C_O), rotation_error_deg(best, scene.T_C_O) + 0.35)
        << "seed " << seed;
    EXPECT_LT(translation_error_m(result.T_C_O, scene.T_C_O), translation_error_m(best, scene.T_C_O) + 0.005)
        << "seed " << seed;
    EXPECT_LT(result.rms_px, 1.6);
    int true_inliers = 0, wrongly_accepted = 0;
    for (bool o : scene.is_outlier) true_inliers += !o;
    for (int i : result.inliers) wrongly_accepted += scene.is_outlier[i];
    // At 1 px noise a 2 px gate keeps 1 - exp(-2) = 86% of the good points.
    EXPECT_GT(result.num_inliers() - wrongly_accepted, 0.8 * true_inliers);
    EXPECT_LT(wrongly_accepted, 0.02 * result.num_inliers());
  }
}

TEST(PnpRansac, IsReproducibleForAGivenSeed) {
  const SyntheticScene scene = default_scene(21);
  PnpRansac a, b;
  PnpResult ra, rb;
  PnpOptions options;
  options.refine = false;
  a.solve(scene.points, kCamera, options, nullptr, &ra);
  b.solve(scene.points, kCamera, options, nullptr, &rb);
  ASSERT_TRUE(ra.ok());
  EXPECT_EQ(ra.T_C_O.matrix(), rb.T_C_O.matrix());
  EXPECT_EQ(ra.inliers, rb.inliers);
}

TEST(PnpRansac, ConfidenceEndsTheSearchEarly) {
  const SyntheticScene scene = default_scene(22);
  PnpRansac solver;
  PnpResult result;
  PnpOptions options;
  options.confidence = 0.99;
  ASSERT_TRUE(solver.solve(scene.points, kCamera, options, nullptr, &result) == PnpStatus::kOk);
  EXPECT_LT(result.iterations, 60);
  options.confidence = 1.0;
  ASSERT_TRUE(solver.solve(scene.points, kCamera, options, nullptr, &result) == PnpStatus::kOk);
  EXPECT_EQ(result.iterations, 150);
}

TEST(PnpRansac, ConvergesFromTheInitialGuessWithOneIteration) {
  const SyntheticScene scene = default_scene(23);
  const Eigen::Isometry3d guess = perturbed(scene.T_C_O, 0.01, 0.01);
  PnpOptions options;
  options.max_iterations = 1;  // the guess alone: no sample is drawn
  PnpRansac solver;
  PnpResult result;
  ASSERT_EQ(solver.solve(scene.points, kCamera, options, &guess, &result), PnpStatus::kOk) << result.message;
  EXPECT_EQ(result.iterations, 1);
  EXPECT_TRUE(result.initial_guess_was_best);
  EXPECT_LT(rotation_error_deg(result.T_C_O, scene.T_C_O), 0.5);
  EXPECT_LT(translation_error_m(result.T_C_O, scene.T_C_O), 0.02);
  // Without refinement the guess comes back unchanged.
  options.refine = false;
  ASSERT_EQ(solver.solve(scene.points, kCamera, options, &guess, &result), PnpStatus::kOk);
  EXPECT_LT(max_abs_difference(result.T_C_O, guess), 1e-12);
}

TEST(PnpRansac, AWrongInitialGuessLosesToTheSamples) {
  const SyntheticScene scene = default_scene(24);
  const Eigen::Isometry3d guess = perturbed(scene.T_C_O, 0.5, 0.3);
  PnpRansac solver;
  PnpResult result;
  ASSERT_EQ(solver.solve(scene.points, kCamera, PnpOptions(), &guess, &result), PnpStatus::kOk);
  EXPECT_FALSE(result.initial_guess_was_best);
  EXPECT_LT(rotation_error_deg(result.T_C_O, scene.T_C_O), 0.5);
}

TEST(PnpRansac, AcceptsCoplanarObjectPointsSeenFromOutsideTheirPlane) {
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
  T_C_O.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_C_O.translation() = Eigen::Vector3d(0.05, -0.02, 1.5);
  CorrespondenceSet points;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p_O(u(rng), u(rng), 0.0);
    const Eigen::Vector3d p = T_C_O * p_O;
    points.add(kCamera.fx * p.x() / p.z() + kCamera.cx, kCamera.fy * p.y() / p.z() + kCamera.cy, p_O.x(), p_O.y(), 0.0);
  }
  PnpRansac solver;
  PnpResult result;
  ASSERT_EQ(solver.solve(points, kCamera, PnpOptions(), nullptr, &result), PnpStatus::kOk) << result.message;
  EXPECT_LT(rotation_error_deg(result.T_C_O, T_C_O), 1e-3);
}

// ---- failures ---------------------------------------------------------------------------------------------------

PnpResult solve_expecting_failure(const CorrespondenceSet& points, PnpStatus expected,
                                  const PnpOptions& options = PnpOptions(), const PinholeCamera& camera = kCamera) {
  PnpRansac solver;
  PnpResult result;
  EXPECT_EQ(solver.solve(points, camera, options, nullptr, &result), expected) << result.message;
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(result.message.empty());
  EXPECT_TRUE(result.inliers.empty());
  return result;
}

TEST(PnpRansacFailure, FewerThanSixCorrespondences) {
  const SyntheticScene scene = default_scene(30, 5, 0.0);
  const PnpResult r = solve_expecting_failure(scene.points, PnpStatus::kTooFewCorrespondences);
  EXPECT_NE(r.message.find("5 correspondences"), std::string::npos) << r.message;
}

TEST(PnpRansacFailure, NonFiniteCoordinates) {
  SyntheticScene scene = default_scene(31, 100, 0.0);
  scene.points.y_m[17] = std::numeric_limits<double>::quiet_NaN();
  const PnpResult r = solve_expecting_failure(scene.points, PnpStatus::kNonFiniteInput);
  EXPECT_NE(r.message.find("correspondence 17"), std::string::npos) << r.message;
  scene = default_scene(31, 100, 0.0);
  scene.points.u_px[3] = std::numeric_limits<double>::infinity();
  solve_expecting_failure(scene.points, PnpStatus::kNonFiniteInput);
}

TEST(PnpRansacFailure, IdenticalPoints) {
  CorrespondenceSet points;
  for (int i = 0; i < 50; ++i) points.add(300.0 + i, 200.0 - 0.5 * i * i, 0.1, 0.2, 0.3);
  solve_expecting_failure(points, PnpStatus::kDegenerateConfiguration);
}

TEST(PnpRansacFailure, CollinearObjectPoints) {
  CorrespondenceSet points;
  for (int i = 0; i < 50; ++i) points.add(300.0 + i, 180.0 + 0.01 * i * i, 0.01 * i, 0.02 * i, -0.01 * i);
  const PnpResult r = solve_expecting_failure(points, PnpStatus::kDegenerateConfiguration);
  EXPECT_NE(r.message.find("collinear"), std::string::npos) << r.message;
}

TEST(PnpRansacFailure, CameraInThePlaneOfCoplanarPoints) {
  // Object points in the plane y = 0 of the camera: every one projects onto the row v = cy.
  CorrespondenceSet points;
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(u(rng), 0.0, 2.0 + u(rng));
    points.add(kCamera.fx * p.x() / p.z() + kCamera.cx, kCamera.cy, p.x(), p.y(), p.z());
  }
  solve_expecting_failure(points, PnpStatus::kDegenerateConfiguration);
}

TEST(PnpRansacFailure, PureOutliersFindNoConsensus) {
  PnpOptions options;
  options.min_inliers = 100;
  solve_expecting_failure(default_scene(33, 1000, 1.0).points, PnpStatus::kNoConsensus, options);
}

TEST(PnpRansacFailure, InvalidOptionsAndIntrinsics) {
  const SyntheticScene scene = default_scene(34, 100, 0.0);
  PnpOptions options;
  options.threshold_px = -1.0;
  const PnpResult r = solve_expecting_failure(scene.points, PnpStatus::kInvalidInput, options);
  EXPECT_NE(r.message.find("threshold_px"), std::string::npos);
  options = PnpOptions();
  options.min_correspondences = 3;
  solve_expecting_failure(scene.points, PnpStatus::kInvalidInput, options);
  PinholeCamera bad = kCamera;
  bad.fx = 0.0;
  solve_expecting_failure(scene.points, PnpStatus::kInvalidInput, PnpOptions(), bad);
}

TEST(PnpRansacFailure, MalformedInitialGuess) {
  const SyntheticScene scene = default_scene(35, 100, 0.0);
  Eigen::Isometry3d guess = scene.T_C_O;
  guess.linear() *= 2.0;  // not a rotation
  PnpRansac solver;
  PnpResult result;
  EXPECT_EQ(solver.solve(scene.points, kCamera, PnpOptions(), &guess, &result), PnpStatus::kInvalidInput);
}

}  // namespace
}  // namespace pushflow::pnp_solver
