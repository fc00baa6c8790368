// The pushflow CLI as a user runs it: exit codes, --help, validate messages, run output files, inspect, dot.
#include "test_util.h"

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <map>

namespace pushflow::testing {
namespace {

struct Result {
  int exit_code;
  std::string output;
};

Result pushflow(const std::string& args) {
  const std::string out = temp_path("cli_out");
  const std::string cmd = std::string(PUSHFLOW_BIN) + " " + args + " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::string text;
  for (const auto& l : read_lines(out)) text += l + "\n";
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

const std::string kGraphs = std::string(PUSHFLOW_SOURCE_DIR) + "/tests/graphs/invalid/";

TEST(Cli, HelpExitsZeroForEveryVerb) {
  for (const char* verb : {"", "run", "validate", "inspect", "dot", "bench"}) {
    const Result r = pushflow(std::string(verb) + " --help");
    EXPECT_EQ(r.exit_code, 0) << verb;
    EXPECT_NE(r.output.find("usage: pushflow"), std::string::npos) << verb;
  }
}

TEST(Cli, UnknownVerbAndOptionAreUsageErrors) {
  EXPECT_EQ(pushflow("fly").exit_code, 1);
  EXPECT_EQ(pushflow("run --frobnicate x.pbtxt").exit_code, 1);
  EXPECT_EQ(pushflow("validate").exit_code, 1);
  EXPECT_EQ(pushflow("run x.pbtxt --log-level loud").exit_code, 1);
}

TEST(Cli, ValidateRefusesABadGraphWithExitTwo) {
  const Result r = pushflow("validate " + kGraphs + "unknown_input_port.pbtxt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown_input_port.pbtxt:6: node 'r': unknown input port 'nope'"), std::string::npos)
      << r.output;
}

TEST(Cli, ValidateAcceptsTheSampleGraph) {
  const Result r = pushflow("validate " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok (2 nodes, 1 edges)"), std::string::npos) << r.output;
}

TEST(Cli, RunPrintsTheTableAndWritesProfileAndTrace) {
  const std::string profile = temp_path("cli_profile.json"), trace = temp_path("cli_trace.json");
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt --duration 1 --quiet"
                            " --profile " + profile + " --trace " + trace);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(read_lines(profile).empty());
  EXPECT_FALSE(read_lines(trace).empty());
  const Result table = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt --duration 1 "
                                "--set double.gain=3");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.output.find("counter.out -> double.in"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("counter -> double: n=101"), std::string::npos) << table.output;
}

TEST(Cli, RunWithABadOverrideExitsTwo) {
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt --set double.gain=x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set double.gain=x: node 'double': parameter 'gain' (double): expected a finite number"),
            std::string::npos)
      << r.output;
}

TEST(Cli, InspectListsPluginsAndShowsAContract) {
  const Result list = pushflow("inspect");
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("scalar_source"), std::string::npos) << list.output;
  const Result one = pushflow("inspect scalar_relay");
  EXPECT_EQ(one.exit_code, 0);
  EXPECT_NE(one.output.find("gain"), std::string::npos);
  EXPECT_NE(one.output.find("pushflow.msg.Scalar"), std::string::npos);
  EXPECT_EQ(pushflow("inspect no_such_plugin").exit_code, 2);
}

TEST(Cli, DotWritesGraphviz) {
  const Result r = pushflow("dot " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("digraph pushflow"), std::string::npos);
  EXPECT_NE(r.output.find("\"counter\" -> \"double\""), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pushflow::testing

namespace pushflow::testing {
namespace {

TEST(Cli, TrialsRunEverySweepValueAndAggregateMetrics) {
  const std::string json = temp_path("trials.json");
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/tests/graphs/trials.pbtxt --trials 3 "
                            "--trials-json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 trials, src.count=5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 trials, src.count=7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rec.lines                                3      5.0000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rec.lines                                3      7.0000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("6/6 trials"), std::string::npos) << r.output;
  const std::string check = "python3 -c \"import json,sys; d=json.load(open('" + json +
                            "')); s=[t['seed'] for t in d['combinations'][0]['trials']]; sys.exit(0 if s==[10,11,12] "
                            "else 1)\"";
  EXPECT_EQ(std::system(check.c_str()), 0);
}

TEST(Cli, TrialsStartAtTheSeedSetOnTheCommandLine) {
  const std::string json = temp_path("trials_seed.json");
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/tests/graphs/trials.pbtxt --trials 3 "
                            "--set executor.seed=20 --trials-json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string check = "python3 -c \"import json,sys; d=json.load(open('" + json +
                            "')); s=[t['seed'] for t in d['combinations'][0]['trials']]; sys.exit(0 if s==[20,21,22] "
                            "else 1)\"";
  EXPECT_EQ(std::system(check.c_str()), 0);
}

}  // namespace
}  // namespace pushflow::testing

namespace pushflow::testing {
namespace {

// The shipped zebrapose model's accuracy floor (plugins/zebrapose/README.md).
constexpr double kZebraposeFloorAddMm = 12.0;  // measured 4.1 mm
constexpr double kZebraposeFloorAuc = 0.90;    // measured 1.00 (19 test images)

// Runs a shipped graph (with any extra arguments) and returns the metrics its nodes recorded (from the --profile
// JSON).
std::map<std::string, double> run_and_read_metrics(const std::string& graph) {
  const std::string profile = temp_path("integration_profile.json");
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/" + graph + " --quiet --profile " + profile);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string flat = temp_path("integration_metrics.txt");
  const std::string cmd = "python3 -c \"import json; m=json.load(open('" + profile +
                          "'))['metrics']; print('\\n'.join(k+' '+repr(v) for k,v in m.items()))\" > " + flat;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::map<std::string, double> metrics;
  for (const auto& line : read_lines(flat)) {
    const size_t space = line.find(' ');
    metrics[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return metrics;
}

// A recorded metric; a missing one fails the test rather than reading as 0.
double metric(const std::map<std::string, double>& m, const std::string& name) {
  const auto it = m.find(name);
  if (it == m.end()) {
    ADD_FAILURE() << "no metric " << name;
    return std::nan("");
  }
  return it->second;
}

TEST(Integration, MocapLoopPushesTheBoxToTheGoal) {
  auto m = run_and_read_metrics("push_mocap.pbtxt");
  EXPECT_EQ(metric(m, "world.success"), 1.0);
  EXPECT_LE(metric(m, "world.final_goal_distance_m"), 1.0);
  EXPECT_LT(metric(m, "prediction_error.translation_error_m"), 0.02);  // the predictor's t+1 pose against ground truth
}

TEST(Integration, VisionLoopWithTheCnnReachesTheGoal) {
  auto m = run_and_read_metrics("push_vision.pbtxt");  // the shipped zebrapose model
  EXPECT_EQ(metric(m, "world.success"), 1.0);
  EXPECT_LT(metric(m, "vision_error.translation_error_m"), 0.05);
  EXPECT_GT(metric(m, "accuracy.estimates"), 30.0);
  EXPECT_LT(metric(m, "accuracy.add_mm"), 40.0);
  EXPECT_GT(metric(m, "accuracy.auc_add_thesis"), 0.5);
  EXPECT_GT(metric(m, "accuracy.roi_miou"), 0.5);
}

// The shipped model on a small test set it never saw (another seed than the training data's): the accuracy floor
// stated in plugins/zebrapose/README.md, RoI from the ground-truth box, 150 PnP iterations.
TEST(Integration, ShippedZebraposeModelMeetsItsAccuracyFloor) {
  const std::string dataset = temp_path("floor_dataset");
  std::filesystem::remove_all(dataset);
  const Result made = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/make_dataset.pbtxt --quiet "
                               "--set executor.seed=9001 --set bop.num_images=100 --set bop.output_dir=" + dataset +
                               " --set driver.step_log=" + dataset + "/step_log.csv");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  auto m = run_and_read_metrics("eval_bop_zebrapose.pbtxt --set player.dataset_dir=" + dataset +
                                " --set accuracy.results_csv=" + dataset + "/results.csv");
  EXPECT_GE(metric(m, "accuracy.estimates"), 15.0);
  EXPECT_LT(metric(m, "accuracy.add_mm"), kZebraposeFloorAddMm);
  EXPECT_GT(metric(m, "accuracy.auc_add_thesis"), kZebraposeFloorAuc);
}

TEST(Integration, VisionLoopWithRenderCodesReachesTheGoal) {
  auto m = run_and_read_metrics("push_vision_ablation_gt_codes.pbtxt");
  EXPECT_EQ(metric(m, "world.success"), 1.0);
  EXPECT_LT(metric(m, "vision_error.translation_error_m"), 0.05);  // PnP on noisy ground-truth codes
  EXPECT_GT(metric(m, "accuracy.estimates"), 30.0);
  EXPECT_LT(metric(m, "accuracy.add_mm"), 40.0);
  EXPECT_GT(metric(m, "accuracy.auc_add_thesis"), 0.5);
  EXPECT_GT(metric(m, "accuracy.roi_miou"), 0.5);  // the predicted RoI against the one the true pose gives
}

}  // namespace
}  // namespace pushflow::testing
