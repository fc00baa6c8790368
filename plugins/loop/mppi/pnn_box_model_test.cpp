// Checks the shipped box model (plugins/assets/pnn_box.pnn) against pushes it never trained on
// (test_assets/pushes_heldout.csv: 8 simulated trials, seeds 900001-900008; the training data used seeds 1-500 and
// 10001-10700). The bounds sit about twice above the errors measured when the model was shipped (README.md).

#include <pushflow/assets.h>
#include <pnn/evaluation.h>
#include <pnn/model_file.h>
#include <pnn/step_log.h>

#include <gtest/gtest.h>

namespace pushflow::pnn {
namespace {

class ShippedBoxModel : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status loaded = load_model(pushflow::asset_path("pnn_box.pnn"), &model_);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    const Status read = read_step_logs({PUSHFLOW_SOURCE_DIR "/plugins/loop/mppi/test_assets/pushes_heldout.csv"}, 0.1,
                                       &held_out_);
    ASSERT_TRUE(read.ok()) << read.message();
    ASSERT_GE(held_out_.size(), 8u);
  }
  Ensemble model_;
  std::vector<Trajectory> held_out_;
};

TEST_F(ShippedBoxModel, IsAnEnsembleOfThree) {
  EXPECT_EQ(model_.num_members(), 3);
  EXPECT_EQ(model_.check_consistency(), "");
}

TEST_F(ShippedBoxModel, OneStepErrorOnHeldOutPushesIsSmall) {
  const PredictionError e = open_loop_error(model_, held_out_, 1);
  ASSERT_GT(e.count, 800);
  EXPECT_LT(e.mean_position_m, 0.002);  // measured 0.7 mm
  EXPECT_LT(e.mean_yaw_rad, 0.005);     // measured 0.0019 rad
  EXPECT_LT(e.mean_position_m, 0.1 * e.still_mean_position_m);
}

TEST_F(ShippedBoxModel, TwentyStepOpenLoopErrorOnHeldOutPushesIsSmall) {
  const PredictionError replayed = open_loop_error(model_, held_out_, 20, RobotInRollout::kLogged);
  ASSERT_GT(replayed.count, 700);
  EXPECT_LT(replayed.mean_position_m, 0.03);  // measured 14.9 mm
  EXPECT_LT(replayed.mean_yaw_rad, 0.03);     // measured 0.0135 rad
  // As the controller rolls out: the robot from unicycle kinematics as well.
  const PredictionError rolled = open_loop_error(model_, held_out_, 20, RobotInRollout::kUnicycle);
  EXPECT_LT(rolled.mean_position_m, 0.07);  // measured 34.1 mm
  EXPECT_LT(rolled.mean_yaw_rad, 0.10);     // measured 0.0505 rad
  EXPECT_LT(rolled.mean_position_m, 0.1 * rolled.still_mean_position_m);
}

}  // namespace
}  // namespace pushflow::pnn
