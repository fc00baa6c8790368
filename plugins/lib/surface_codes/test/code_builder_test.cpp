#include "surface_codes/code_builder.h"
#include "surface_codes/surface_sampling.h"

#include "object_model/testing_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

namespace pushflow::surface_codes {
namespace {

std::vector<Eigen::Vector3f> random_points(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(-1, 1);
  std::vector<Eigen::Vector3f> points(n);
  for (auto& p : points) p = Eigen::Vector3f(uniform(rng), 0.5f * uniform(rng), 0.2f * uniform(rng));
  return points;
}

// Number of points in every group of one level (group = the first `level` bits of the class).
std::vector<int> group_sizes(const std::vector<uint32_t>& classes, int levels, int level) {
  std::vector<int> sizes(size_t{1} << level, 0);
  for (uint32_t c : classes) ++sizes[c >> (levels - level)];
  return sizes;
}

TEST(CodeBuilder, EverySplitGivesHalvesThatDifferByAtMostOne) {
  const int levels = 8;
  const auto points = random_points(3001, 7);  // odd, and not a multiple of 2^levels
  const auto classes = assign_surface_codes(points, {levels, 20});
  ASSERT_EQ(classes.size(), points.size());
  for (int level = 1; level <= levels; ++level) {
    const auto sizes = group_sizes(classes, levels, level);
    for (size_t g = 0; g < sizes.size(); g += 2) {
      EXPECT_LE(std::abs(sizes[g] - sizes[g + 1]), 1) << "level " << level << " siblings " << g;
      EXPECT_LE(sizes[g], sizes[g + 1]) << "the 0 half gets floor(n / 2)";
    }
    const auto [lo, hi] = std::minmax_element(sizes.begin(), sizes.end());
    EXPECT_LE(*hi - *lo, 1) << "level " << level;
  }
}

TEST(CodeBuilder, FirstBitSeparatesTwoDistantClusters) {
  std::vector<Eigen::Vector3f> points = random_points(200, 1);
  for (size_t i = 100; i < 200; ++i) points[i].z() += 10.0f;  // a second cluster far along z
  const auto classes = assign_surface_codes(points, {4, 20});
  const uint32_t first_cluster_bit = classes[0] >> 3;
  for (size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(classes[i] >> 3, i < 100 ? first_cluster_bit : 1 - first_cluster_bit) << "point " << i;
  }
}

TEST(CodeBuilder, SplitsAreSpatiallyCoherent) {
  // 2-means halves of a long thin bar are its two ends: every point of half 0 lies on one side of every point of
  // half 1 along the bar.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 64; ++i) points.emplace_back(static_cast<float>(i), 0.01f * (i % 3), 0.0f);
  const auto classes = assign_surface_codes(points, {6, 20});
  std::vector<uint32_t> sorted = classes;
  EXPECT_TRUE(std::is_sorted(classes.begin(), classes.end()) ||
              std::is_sorted(classes.rbegin(), classes.rend()));
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << "64 points, 64 classes: one each";
}

TEST(CodeBuilder, IsDeterministic) {
  const TriangleMesh box = object_model::testing::make_box_mesh(0.49, 0.33, 0.365);
  const auto points_a = sample_surface_points(box, 5000, 42);
  const auto points_b = sample_surface_points(box, 5000, 42);
  ASSERT_EQ(points_a, points_b);
  EXPECT_EQ(assign_surface_codes(points_a, {10, 20}), assign_surface_codes(points_b, {10, 20}));
  EXPECT_NE(sample_surface_points(box, 5000, 43), points_a);
}

TEST(CodeBuilder, FewerPointsThanClassesLeavesExactlyTheRestEmpty) {
  const auto points = random_points(100, 3);
  const auto classes = assign_surface_codes(points, {8, 20});
  std::map<uint32_t, int> used;
  for (uint32_t c : classes) ++used[c];
  EXPECT_EQ(used.size(), 100u);  // balanced halving never puts two points together while classes are left
}

TEST(SurfaceSampling, IsAreaWeighted) {
  // The two 1 x 1 faces (z = +-0.05) of a 1 x 1 x 0.1 box hold 2 / 2.4 of its area.
  const TriangleMesh box = object_model::testing::make_box_mesh(1.0, 1.0, 0.1);
  const auto points = sample_surface_points(box, 24000, 5);
  int on_large_faces = 0;
  for (const auto& p : points) on_large_faces += std::abs(std::abs(p.z()) - 0.05f) < 1e-6f;
  const double expected = 24000 * 2.0 / 2.4;
  EXPECT_NEAR(on_large_faces, expected, 4 * std::sqrt(expected));
  for (const auto& p : points) {
    ASSERT_LE(p.cwiseAbs().maxCoeff(), 0.5f + 1e-6f);
  }
}

}  // namespace
}  // namespace pushflow::surface_codes
