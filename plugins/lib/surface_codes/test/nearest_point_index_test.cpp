#include "surface_codes/nearest_point_index.h"

#include <gtest/gtest.h>

#include <random>

namespace pushflow::surface_codes {
namespace {

TEST(NearestPointIndex, AgreesWithBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uniform(-1, 1);
  std::vector<Eigen::Vector3f> points(2000);
  std::vector<int> ids(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    points[i] = Eigen::Vector3f(uniform(rng), uniform(rng), 0.1f * uniform(rng));
    ids[i] = static_cast<int>(1000 + i);
  }
  const NearestPointIndex index(points, ids);
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3f query(1.2f * uniform(rng), 1.2f * uniform(rng), uniform(rng));
    float best = 1e30f;
    for (const auto& p : points) best = std::min(best, (p - query).squaredNorm());
    const int found = index.nearest(query);
    ASSERT_GE(found, 1000);
    EXPECT_FLOAT_EQ((points[found - 1000] - query).squaredNorm(), best) << "query " << q;
  }
}

TEST(NearestPointIndex, EmptyIndexAnswersMinusOne) {
  const NearestPointIndex index({}, {});
  EXPECT_EQ(index.nearest(Eigen::Vector3f::Zero()), -1);
}

}  // namespace
}  // namespace pushflow::surface_codes
