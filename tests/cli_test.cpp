// The pushflow CLI as a user runs it: exit codes, --help, validate messages, run output files, inspect, dot.
#include "test_util.h"

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>
#include <vector>

namespace pushflow::testing {
namespace {

struct Result {
  int exit_code;
  std::string output;
};

// Runs a tool's binary with args (shell words); its exit code and its stdout and stderr together.
Result run_tool(const std::string& binary, const std::string& args) {
  const std::string out = temp_path("cli_out");
  const std::string cmd = binary + " " + args + " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::string text;
  for (const auto& l : read_lines(out)) text += l + "\n";
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

Result pushflow(const std::string& args) { return run_tool(PUSHFLOW_BIN, args); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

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

// A count, duration or size is taken only when the whole text is a number in range; anything else exits 1 with a
// message naming the flag, before anything runs.
TEST(Cli, BadNumbersAreUsageErrorsNamingTheFlag) {
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + graph + " --trials 1e3", "--trials needs a whole number, got '1e3'"},
      {"run " + graph + " --trials 2x", "--trials needs a whole number, got '2x'"},
      {"run " + graph + " --trials 0", "--trials must be in [1, 1000000], got 0"},
      {"run " + graph + " --trials 99999999999999999999999", "--trials is out of range"},
      {"run " + graph + " --duration nan", "--duration needs a finite number, got 'nan'"},
      {"run " + graph + " --duration inf", "--duration needs a finite number, got 'inf'"},
      {"run " + graph + " --duration -1", "--duration must be in [0, "},
      {"run " + graph + " --duration 1s", "--duration needs a finite number, got '1s'"},
      {"bench --messages 2.5", "--messages needs a whole number, got '2.5'"},
      {"bench --messages 99999999999999999999999", "--messages is out of range"},
      {"bench --repeats abc", "--repeats needs a whole number, got 'abc'"},
      {"bench --repeats 0", "--repeats must be in [1, 1000], got 0"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = pushflow(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, message)) << args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "ratio to raw oneTBB")) << args;  // bench did not run
    EXPECT_FALSE(contains(r.output, "counter -> double")) << args;    // nor did the graph
  }
}

TEST(Cli, AnUnknownOptionGivenLastIsNamedAsUnknown) {
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt";
  for (const std::string& args : std::vector<std::string>{"run " + graph + " --frobnicate",
                                                        "validate " + graph + " --frobnicate",
                                                        "bench --frobnicate", "inspect --frobnicate", "--frobnicate"}) {
    const Result r = pushflow(args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_TRUE(contains(r.output, "unknown option '--frobnicate'")) << args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "needs a value")) << args << "\n" << r.output;
  }
  const Result missing = pushflow("run " + graph + " --trials");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.output, "--trials needs a value")) << missing.output;
}

TEST(Cli, CommonOptionsGoBeforeOrAfterTheVerbAndRepeat) {
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt";
  for (const std::string& sets : std::vector<std::string>{"--set double.nope=1 --set double.gain=3",
                                                          "--set double.gain=3 --set double.nope=1"}) {
    const Result r = pushflow("run " + graph + " --duration 1 " + sets);  // every --set is applied, in order
    EXPECT_EQ(r.exit_code, 2) << sets << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "--set double.nope=1: node 'double': unknown parameter 'nope'")) << r.output;
  }
  const Result mixed = pushflow("--set double.gain=3 run " + graph + " --quiet --set double.nope=1");
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  const Result before = pushflow("--set double.gain=3 run " + graph + " --duration 1 --quiet");
  EXPECT_EQ(before.exit_code, 0) << before.output;
  EXPECT_EQ(pushflow("run " + graph + " another.pbtxt").exit_code, 1);
}

TEST(Cli, InspectMarkdownPrintsThePortAndParameterTables) {
  const Result r = pushflow("inspect scalar_relay --markdown");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "| name | type | default wiring | required | doc |\n|---|---|---|---|---|\n"
                                 "| `in` | `pushflow.msg.Scalar` | EXACT | yes | value |\n"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "| name | type | doc |\n|---|---|---|\n| `out` | `pushflow.msg.Scalar` |")) << r.output;
  EXPECT_TRUE(contains(r.output, "| name | type | default | range or choices | doc |\n|---|---|---|---|---|\n"
                                 "| `gain` | double | `1` | [-1000000000, 1000000000] | multiplier |\n"))
      << r.output;
  EXPECT_EQ(pushflow("inspect --markdown").exit_code, 1);  // needs a plugin
  EXPECT_EQ(pushflow("inspect no_such_plugin --markdown").exit_code, 2);
}

// Every tool: --help exits 0 with its usage; an unknown option (given last, too) and a bad number exit 1 with a
// message naming the flag. Each row: the binary, its name, its required options, and a bad number for one flag.
struct Tool {
  std::string binary, name, required, bad_number, message;
};

std::vector<Tool> tools() {
  const std::string data = std::string(PUSHFLOW_SOURCE_DIR) + "/tools/pose_metrics/testdata";
  std::vector<Tool> t = {{PUSHFLOW_BIN, "pushflow", "bench", "--repeats 2x", "--repeats needs a whole number"}};
#ifdef PUSHFLOW_POSE_METRICS_BIN
  t.push_back({PUSHFLOW_POSE_METRICS_BIN, "pushflow-pose-metrics",
               "--results " + data + "/results.csv --scene-gt " + data + "/000002/scene_gt.json --model " + data +
                   "/box.ply",
               "--points 1e3", "--points needs a whole number, got '1e3'"});
#endif
#ifdef PUSHFLOW_SURFACE_CODES_BIN
  t.push_back({PUSHFLOW_SURFACE_CODES_BIN, "pushflow-surface-codes", "--mesh m.ply --out c.pfcodes", "--levels 25",
               "--levels must be in [1, 24], got 25"});
#endif
#ifdef PUSHFLOW_CODE_LABELS_BIN
  t.push_back({PUSHFLOW_CODE_LABELS_BIN, "pushflow-code-labels", "--dataset /nonexistent", "--model",
               "--model needs a value"});
#endif
#ifdef PUSHFLOW_TRAIN_PNN_BIN
  t.push_back({PUSHFLOW_TRAIN_PNN_BIN, "pushflow-train-pnn", "--out x.pnn log.csv", "--epochs 2.5",
               "--epochs needs a whole number, got '2.5'"});
#endif
#ifdef PUSHFLOW_COLLECT_PUSHES_BIN
  t.push_back({PUSHFLOW_COLLECT_PUSHES_BIN, "pushflow-collect-pushes", "--out /nonexistent/x.csv",
               "--episodes 99999999999999999999999", "--episodes is out of range"});
#endif
#ifdef PUSHFLOW_EVALUATE_MPPI_BIN
  t.push_back({PUSHFLOW_EVALUATE_MPPI_BIN, "pushflow-evaluate-mppi", "--model /nonexistent.pnn", "--trials 1e3",
               "--trials needs a whole number, got '1e3'"});
#endif
  return t;
}

TEST(Tools, EveryToolPrintsItsHelpAndExitsZero) {
  for (const Tool& tool : tools()) {
    const Result r = run_tool(tool.binary, "--help");
    EXPECT_EQ(r.exit_code, 0) << tool.name << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "usage: " + tool.name)) << tool.name << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "--help")) << tool.name << "\n" << r.output;
  }
}

TEST(Tools, EveryToolRefusesAnUnknownOptionWithExitOne) {
  for (const Tool& tool : tools()) {
    for (const std::string& args : {"--frobnicate " + tool.required, tool.required + " --frobnicate"}) {
      const Result r = run_tool(tool.binary, args);
      EXPECT_EQ(r.exit_code, 1) << tool.name << " " << args << "\n" << r.output;
      EXPECT_TRUE(contains(r.output, tool.name + ": unknown option '--frobnicate'")) << tool.name << " " << args
                                                                                        << "\n" << r.output;
      EXPECT_FALSE(contains(r.output, "needs a value")) << tool.name << " " << args << "\n" << r.output;
    }
  }
}

TEST(Tools, EveryToolRefusesABadNumberNamingTheFlag) {
  for (const Tool& tool : tools()) {
    const Result r = run_tool(tool.binary, tool.required + " " + tool.bad_number);
    EXPECT_EQ(r.exit_code, 1) << tool.name << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, tool.name + ": " + tool.message)) << tool.name << "\n" << r.output;
  }
}

// The text columns stay apart however long a name: a type longer than its column still has a space before the doc.
TEST(Cli, InspectSeparatesTypeAndDoc) {
  const Result r = pushflow("inspect mppi");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "pushflow.mppi.PlannedRollout the optimized plan")) << r.output;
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

TEST(Cli, TrialsTableKeepsALongMetricNameApartFromItsCount) {
  const std::string graph = temp_path("trials_long_name.pbtxt");
  std::ofstream(graph) << "executor { clock: SIM seed: 10 }\n"
                          "node { name: \"src\" plugin: \"scalar_source\" param { key: \"count\" value: \"5\" } }\n"
                          "node { name: \"a_recorder_named_longer_than_the_column\" plugin: \"test_recorder\"\n"
                          "  param { key: \"path\" value: \"/dev/null\" } input { port: \"a\" from: \"src.out\" } }\n";
  const Result r = pushflow("run " + graph + " --trials 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "a_recorder_named_longer_than_the_column.lines      2      5.0000")) << r.output;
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
