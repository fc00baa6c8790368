#include "pnn/ensemble.h"
#include "pnn/evaluation.h"
#include "pnn/model_file.h"
#include "pnn/normal_sampler.h"
#include "pnn/propagator.h"
#include "pnn/push_features.h"
#include "pnn/step_log.h"
#include "pnn/trainer.h"

#include <pushflow/planar_pose.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace pushflow::pnn {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/pnn_test_" + name;
}

StateBatch random_states(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  StateBatch s(kStateDim, n);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < kStateDim; ++r) s(r, i) = 2.0f * u(rng);
  }
  return s;
}

ControlBatch random_controls(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  ControlBatch c(kControlDim, n);
  for (int i = 0; i < n; ++i) c.col(i) << 0.5f * u(rng), 0.5f * u(rng);
  return c;
}

// Moves a state by a planar rigid motion of the world frame (rotation by `yaw`, then translation).
StateBatch move_world(const StateBatch& s, float yaw, float tx, float ty) {
  StateBatch out = s;
  const float c = std::cos(yaw), sn = std::sin(yaw);
  for (int i = 0; i < s.cols(); ++i) {
    out(kRobotX, i) = c * s(kRobotX, i) - sn * s(kRobotY, i) + tx;
    out(kRobotY, i) = sn * s(kRobotX, i) + c * s(kRobotY, i) + ty;
    out(kRobotTheta, i) = s(kRobotTheta, i) + yaw;
    out(kObjectX, i) = c * s(kObjectX, i) - sn * s(kObjectY, i) + tx;
    out(kObjectY, i) = sn * s(kObjectX, i) + c * s(kObjectY, i) + ty;
    out(kObjectTheta, i) = s(kObjectTheta, i) + yaw;
    out(kObjectVx, i) = c * s(kObjectVx, i) - sn * s(kObjectVy, i);
    out(kObjectVy, i) = sn * s(kObjectVx, i) + c * s(kObjectVy, i);
  }
  return out;
}

TEST(PushFeatures, TargetsRoundTripToTheNextObjectState) {
  std::mt19937 rng(3);
  const StateBatch s = random_states(50, rng);
  const StateBatch s1 = random_states(50, rng);
  Eigen::MatrixXf targets;
  encode_targets(s, s1, &targets);
  ObjectBatch next;
  apply_targets(s, targets, &next);
  for (int i = 0; i < 50; ++i) {
    EXPECT_NEAR(next(kX, i), s1(kObjectX, i), 1e-5f);
    EXPECT_NEAR(next(kY, i), s1(kObjectY, i), 1e-5f);
    EXPECT_NEAR(wrap_angle(next(kTheta, i) - s1(kObjectTheta, i)), 0.0f, 1e-5f);
    EXPECT_NEAR(next(kVx, i), s1(kObjectVx, i), 1e-5f);
    EXPECT_NEAR(next(kOmega, i), s1(kObjectOmega, i), 1e-5f);
  }
}

TEST(PushFeatures, AreInvariantToTheWorldFrame) {
  std::mt19937 rng(4);
  const StateBatch s = random_states(20, rng), s1 = random_states(20, rng);
  const ControlBatch u = random_controls(20, rng);
  Eigen::MatrixXf f, f_moved, t, t_moved;
  encode_features(s, u, &f);
  encode_features(move_world(s, 1.1f, 3.0f, -2.0f), u, &f_moved);
  encode_targets(s, s1, &t);
  encode_targets(move_world(s, 1.1f, 3.0f, -2.0f), move_world(s1, 1.1f, 3.0f, -2.0f), &t_moved);
  EXPECT_LT((f - f_moved).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_LT((t - t_moved).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(Ensemble, BatchedPredictionEqualsPerSamplePrediction) {
  std::mt19937 rng(5);
  Ensemble model = Ensemble::random(3, {32, 32}, Activation::kSilu, rng);
  model.input.mean.setConstant(0.1f);
  model.input.std.setConstant(2.0f);
  model.target.std.setConstant(0.5f);
  Eigen::MatrixXf features;
  encode_features(random_states(40, rng), random_controls(40, rng), &features);
  PredictScratch scratch;
  for (int m = 0; m < 3; ++m) {
    Eigen::MatrixXf mean, var;
    model.predict(m, features, &mean, &var, &scratch);
    for (int i = 0; i < 40; ++i) {
      Eigen::MatrixXf mean1, var1;
      model.predict(m, features.col(i), &mean1, &var1, &scratch);
      EXPECT_LT((mean.col(i) - mean1).cwiseAbs().maxCoeff(), 1e-5f);
      EXPECT_LT((var.col(i) - var1).cwiseAbs().maxCoeff(), 1e-5f);
    }
  }
}

TEST(Ensemble, LogVarianceStaysInsideItsSoftBounds) {
  std::mt19937 rng(6);
  Ensemble model = Ensemble::random(1, {16}, Activation::kTanh, rng);
  auto& last = (*model.members[0].net.mutable_layers()).back();
  last.bias.tail(kTargetDim) << 1e3f, -1e3f, 0, 0, 0, 0;  // raw log-variance far outside the bounds
  Eigen::MatrixXf x = Eigen::MatrixXf::Zero(kFeatureDim, 1), mean, logvar, raw;
  MlpScratch scratch;
  model.predict_standardized(0, x, &mean, &logvar, &scratch, &raw);
  EXPECT_LE(logvar(0, 0), model.members[0].max_logvar(0) + 1e-4f);
  EXPECT_GE(logvar(1, 0), model.members[0].min_logvar(1) - 1e-4f);
  EXPECT_TRUE(logvar.allFinite());
}

TEST(ModelFile, SaveThenLoadGivesTheSameModel) {
  std::mt19937 rng(7);
  Ensemble model = Ensemble::random(3, {24, 16}, Activation::kRelu, rng);
  model.input.mean.setRandom();
  model.target.std.setConstant(0.25f);
  model.members[1].max_logvar.setConstant(0.3f);
  model.note = "unit test model";
  const std::string path = temp_path("round_trip.pnn");
  ASSERT_TRUE(save_model(model, path).ok());
  Ensemble loaded;
  const Status s = load_model(path, &loaded);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(loaded.note, "unit test model");
  ASSERT_EQ(loaded.num_members(), 3);
  EXPECT_EQ(loaded.members[0].net.activation(), Activation::kRelu);
  EXPECT_EQ(loaded.input.mean, model.input.mean);
  EXPECT_EQ(loaded.members[1].max_logvar, model.members[1].max_logvar);
  for (int m = 0; m < 3; ++m) {
    const auto& a = model.members[m].net.layers();
    const auto& b = loaded.members[m].net.layers();
    ASSERT_EQ(a.size(), b.size());
    for (size_t l = 0; l < a.size(); ++l) {
      EXPECT_EQ(a[l].weight, b[l].weight);
      EXPECT_EQ(a[l].bias, b[l].bias);
    }
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A header that claims more than the file holds is refused by its sizes, before the networks are allocated
// (tests/fuzz/corpus/pnn_model/regression_claims_1GB.pnn: 236 bytes claiming 64 members of 16 layers of 4096 took
// 1 GB and 24 s to be refused).
TEST(ModelFile, AHeaderClaimingMoreThanTheFileHoldsIsRefusedByItsSizes) {
  std::mt19937 rng(9);
  const Ensemble model = Ensemble::random(1, {8}, Activation::kTanh, rng);
  const std::string path = temp_path("claims_more.pnn");
  ASSERT_TRUE(save_model(model, path).ok());
  std::string bytes = read_bytes(path);
  const uint32_t members = 64, width = 4096;  // u32 members at byte 20, the one hidden width at byte 28
  bytes.replace(20, 4, reinterpret_cast<const char*>(&members), 4);
  bytes.replace(28, 4, reinterpret_cast<const char*>(&width), 4);
  write_bytes(path, bytes);
  Ensemble loaded;
  const Status s = load_model(path, &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("file ends in member 0: 64 members of layers 11-4096-12 need"), std::string::npos)
      << s.message();
  EXPECT_EQ(loaded.num_members(), 0);
}

TEST(ModelFile, MalformedFilesAreRefusedWithTheFileAndTheReason) {
  std::mt19937 rng(8);
  const Ensemble model = Ensemble::random(2, {8}, Activation::kSilu, rng);
  const std::string good = temp_path("good.pnn");
  ASSERT_TRUE(save_model(model, good).ok());
  const std::string bytes = read_bytes(good);
  Ensemble loaded;

  const std::string truncated = temp_path("truncated.pnn");
  write_bytes(truncated, bytes.substr(0, bytes.size() - 40));
  Status s = load_model(truncated, &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(truncated), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("member 1"), std::string::npos) << s.message();

  const std::string bad_magic = temp_path("bad_magic.pnn");
  write_bytes(bad_magic, "not a model at all");
  s = load_model(bad_magic, &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("magic"), std::string::npos) << s.message();

  std::string wrong_version = bytes;
  wrong_version[8] = 9;
  write_bytes(temp_path("version.pnn"), wrong_version);
  s = load_model(temp_path("version.pnn"), &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("version 9"), std::string::npos) << s.message();

  std::string not_finite = bytes;
  const float nan = std::nanf("");
  not_finite.replace(not_finite.size() - 8, 4, reinterpret_cast<const char*>(&nan), 4);  // last bias
  write_bytes(temp_path("nan.pnn"), not_finite);
  s = load_model(temp_path("nan.pnn"), &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("non-finite"), std::string::npos) << s.message();

  std::string trailing = bytes + "xx";
  write_bytes(temp_path("trailing.pnn"), trailing);
  EXPECT_FALSE(load_model(temp_path("trailing.pnn"), &loaded).ok());

  s = load_model(temp_path("does_not_exist.pnn"), &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cannot open"), std::string::npos);
}

TEST(ModelFile, RecordsTheTrainingStepAndStillReadsVersionOneFiles) {
  std::mt19937 rng(9);
  Ensemble model = Ensemble::random(2, {8}, Activation::kSilu, rng);
  model.note = "a note before the step";
  model.step_s = 0.1;
  const std::string path = temp_path("step.pnn");
  ASSERT_TRUE(save_model(model, path).ok());
  Ensemble loaded;
  ASSERT_TRUE(load_model(path, &loaded).ok());
  EXPECT_EQ(loaded.step_s, 0.1);
  // The same model as version 1 wrote it: no step after the note.
  std::string bytes = read_bytes(path);
  const size_t after_note = bytes.find("a note before the step") + 22;
  bytes.erase(after_note, sizeof(double));
  bytes[8] = 1;
  write_bytes(temp_path("version1.pnn"), bytes);
  const Status s = load_model(temp_path("version1.pnn"), &loaded);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(loaded.step_s, 0.0);
  EXPECT_EQ(loaded.members[1].net.layers()[0].weight, model.members[1].net.layers()[0].weight);
}

TEST(ModelFile, AFolderIsRefusedByName) {
  const std::string folder = temp_path("a_folder.pnn");
  std::filesystem::create_directories(folder);
  Ensemble loaded;
  const Status s = load_model(folder, &loaded);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "model file '" + folder + "': is a folder, not a file");
}

TEST(NormalSampler, ProducesStandardNormalSamples) {

  NormalSampler sampler(42);
  Eigen::MatrixXf x(7, 3001);
  sampler.fill(x);
  EXPECT_NEAR(x.mean(), 0.0f, 0.02f);
  EXPECT_NEAR(std::sqrt(x.array().square().mean()), 1.0f, 0.02f);
  EXPECT_NEAR((x.array().abs() < 1.0f).cast<float>().mean(), 0.6827f, 0.01f);
}

// An ensemble whose members are identical and nearly noise-free gives the same step in every mode.
TEST(ObjectPropagator, ModesAgreeWhenMembersAgreeAndAreCertain) {
  std::mt19937 rng(9);
  Ensemble model = Ensemble::random(1, {16}, Activation::kSilu, rng);
  model.members[0].min_logvar.setConstant(-30.0f);
  model.members[0].max_logvar.setConstant(-29.0f);
  model.members.push_back(model.members[0]);
  model.members.push_back(model.members[0]);
  const int samples = 10;
  const StateBatch s = random_states(samples, rng);
  const ControlBatch u = random_controls(samples, rng);
  ObjectBatch reference;
  Eigen::VectorXf spread;
  ObjectPropagator mean(&model, Propagation::kMean);
  mean.step(s, u, samples, &reference, &spread);
  EXPECT_LT(spread.maxCoeff(), 1e-10f);
  for (Propagation mode : {Propagation::kTs1, Propagation::kTsInf}) {
    ObjectPropagator p(&model, mode, 11);
    ASSERT_EQ(p.particles_per_sample(), 3);
    const StateBatch s3 = s.replicate(1, 3);
    const ControlBatch u3 = u.replicate(1, 3);
    ObjectBatch next;
    p.step(s3, u3, samples, &next, &spread);
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((next.middleCols(k * samples, samples) - reference).cwiseAbs().maxCoeff(), 1e-4f) << to_string(mode);
    EXPECT_LT(spread.maxCoeff(), 1e-8f);
  }
}

TEST(ObjectPropagator, DifferentMembersDisagree) {
  std::mt19937 rng(10);
  const Ensemble model = Ensemble::random(3, {16}, Activation::kSilu, rng);
  const StateBatch s = random_states(5, rng);
  const ControlBatch u = random_controls(5, rng);
  ObjectBatch next;
  Eigen::VectorXf spread;
  ObjectPropagator mean(&model, Propagation::kMean);
  mean.step(s, u, 5, &next, &spread);
  EXPECT_GT(spread.minCoeff(), 0.0f);
}

// Synthetic pushing: the box is carried along by the robot's command, plus a small drift; a learnable map.
Transitions synthetic_pushes(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Transitions t;
  t.states = random_states(n, rng);
  t.controls = random_controls(n, rng);
  t.next_states = t.states;
  for (int i = 0; i < n; ++i) {
    const float th = t.states(kRobotTheta, i), v = t.controls(0, i), w = t.controls(1, i);
    t.next_states(kObjectX, i) += 0.1f * v * std::cos(th) + 0.002f * u(rng);
    t.next_states(kObjectY, i) += 0.1f * v * std::sin(th) + 0.002f * u(rng);
    t.next_states(kObjectTheta, i) += 0.1f * w;
    t.next_states(kObjectVx, i) = v * std::cos(th);
    t.next_states(kObjectVy, i) = v * std::sin(th);
    t.next_states(kObjectOmega, i) = w;
  }
  return t;
}

TEST(Trainer, ReducesTheLossOnASmallSyntheticSet) {
  std::mt19937 rng(11);
  const Transitions train = synthetic_pushes(1500, rng), held_out = synthetic_pushes(300, rng);
  TrainOptions options;
  options.hidden = {32, 32};
  options.batch_size = 64;
  options.learning_rate = 3e-3f;
  ASSERT_EQ(options.check(), "");
  Trainer trainer(options, train);
  const float before = trainer.nll(held_out);
  for (int epoch = 0; epoch < 25; ++epoch) trainer.train_epoch();
  const float after = trainer.nll(held_out);
  EXPECT_LT(after, before - 1.0f) << "before " << before << " after " << after;
  EXPECT_TRUE(trainer.model().check_consistency().empty());
}

TEST(StepLog, WritesReadsAndSplitsAtGaps) {
  const std::string path = temp_path("log.csv");
  StepLogWriter writer;
  ASSERT_TRUE(writer.open(path).ok());
  Eigen::Matrix<float, kStateDim, 1> state;
  for (int i = 0; i < 6; ++i) {
    state.setConstant(static_cast<float>(i));
    const double t = i < 4 ? 0.1 * i : 0.1 * i + 1.0;  // a gap before row 4
    writer.write("3", t, state, 0.2f, -0.1f);
  }
  ASSERT_TRUE(writer.close().ok());
  std::vector<Trajectory> trajectories;
  const Status s = read_step_logs({path}, 0.1, &trajectories);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(trajectories.size(), 2u);
  EXPECT_EQ(trajectories[0].steps(), 4);
  EXPECT_EQ(trajectories[1].steps(), 2);
  EXPECT_FLOAT_EQ(trajectories[0].states(kObjectX, 2), 2.0f);
  EXPECT_FLOAT_EQ(trajectories[0].controls(1, 0), -0.1f);
  EXPECT_EQ(transitions_of(trajectories).size(), 3 + 1);
}

TEST(StepLog, MalformedRowsNameTheFileAndLine) {
  const std::string path = temp_path("bad.csv");
  std::ofstream(path) << kStepLogHeader << "\n0,0,1,2,3,4,5,6,7,8,9,10,11,12,13\n0,0.1,1,2,x,4,5,6,7,8,9,10,11,12,13\n";
  std::vector<Trajectory> trajectories;
  Status s = read_step_logs({path}, 0.1, &trajectories);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("line 3 column 5"), std::string::npos) << s.message();
  std::ofstream(path) << "a,b\n";
  s = read_step_logs({path}, 0.1, &trajectories);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("header"), std::string::npos) << s.message();
}

TEST(Evaluation, APerfectModelHasNoOpenLoopError) {
  // A model that always predicts "no change" is perfect on a log where the box never moves.
  std::mt19937 rng(12);
  Ensemble model = Ensemble::random(2, {8}, Activation::kSilu, rng);
  for (auto& m : model.members) {
    for (auto& layer : *m.net.mutable_layers()) {
      layer.weight.setZero();
      layer.bias.setZero();
    }
  }
  Trajectory t;
  t.episode = "e";
  t.states = random_states(1, rng).replicate(1, 30);
  t.controls = ControlBatch::Zero(2, 30);
  for (int i = 0; i < 30; ++i) t.t_s.push_back(0.1 * i);
  t.states.row(kObjectVx).setZero();
  t.states.row(kObjectVy).setZero();
  t.states.row(kObjectOmega).setZero();
  const PredictionError e = open_loop_error(model, {t}, 20);
  EXPECT_EQ(e.count, 10);
  EXPECT_LT(e.mean_position_m, 1e-6);
}

}  // namespace
}  // namespace pushflow::pnn
