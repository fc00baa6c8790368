// pose_perturb: the errors it adds have the standard deviations asked for (per axis, over 4000 poses), leave the
// stamp and frames alone, keep to the plane when planar, and repeat for the same seed.

#include "pose_perturb_node.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace pushflow {
namespace {

std::vector<Eigen::Isometry3d> perturb(const Eigen::Isometry3d& T, int n, bool planar, uint64_t seed) {
  PosePerturb node;
  testing::FakeProcessContext ctx(node);
  ctx.set_param("translation_sigma_m", 0.004);
  ctx.set_param("rotation_sigma_rad", 0.03);
  ctx.set_param("planar", planar);
  ctx.set_seed(seed);
  EXPECT_TRUE(node.open(ctx).ok());
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    ctx.set_stamp_ns(i);
    ctx.set_input("pose", pose_to_msg(T, i, frames::kWorld, frames::kObject), i);
    EXPECT_TRUE(ctx.fire(node).ok());
    const msg::Pose* pose = ctx.last_output<msg::Pose>("pose");
    EXPECT_EQ(pose->header().stamp_ns(), i);
    EXPECT_EQ(pose->header().frame_id(), frames::kWorld);
    EXPECT_EQ(pose->child_frame_id(), frames::kObject);
    out.push_back(pose_from_msg(*pose));
  }
  EXPECT_TRUE(node.close(ctx).ok());
  EXPECT_EQ(ctx.metrics().at("poses"), n);
  return out;
}

TEST(PosePerturb, AddsErrorsOfTheGivenSpread) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 2, 0.2);
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Eigen::Isometry3d> out = perturb(T, 4000, false, 3);
  Eigen::Array3d t2 = Eigen::Array3d::Zero(), r2 = Eigen::Array3d::Zero();
  for (const Eigen::Isometry3d& P : out) {
    t2 += (P.translation() - T.translation()).array().square();
    const Eigen::AngleAxisd d(P.linear() * T.linear().transpose());
    r2 += (d.angle() * d.axis()).array().square();
  }
  const Eigen::Array3d t_sigma = (t2 / 4000).sqrt(), r_sigma = (r2 / 4000).sqrt();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(t_sigma[a], 0.004, 0.0002) << "axis " << a;  // 4000 draws: about 1.1% of sigma
    EXPECT_NEAR(r_sigma[a], 0.03, 0.0015) << "axis " << a;
  }
  // The same seed repeats; another seed does not.
  EXPECT_TRUE(perturb(T, 5, false, 3)[4].isApprox(out[4]));
  EXPECT_FALSE(perturb(T, 5, false, 4)[4].isApprox(out[4]));
}

TEST(PosePerturb, PlanarKeepsHeightRollAndPitch) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 0.18;
  for (const Eigen::Isometry3d& P : perturb(T, 200, true, 1)) {
    EXPECT_DOUBLE_EQ(P.translation().z(), 0.18);
    EXPECT_NEAR((P.linear() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace pushflow
