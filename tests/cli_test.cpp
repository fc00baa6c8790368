// The pushflow CLI as a user runs it: exit codes, --help, validate messages, run output files, inspect, dot.
#include "test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <thread>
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

// Whether the shipped plugins of push_mocap are built (a framework-only build, e.g. make sanitize-framework, has
// only the test plugins): tests of the CLI on the shipped graphs skip without them.
bool shipped_plugins_built() {
  for (const char* plugin : {"sim_world", "state_estimator", "mppi", "predictor"})
    if (!std::filesystem::exists(std::string(PUSHFLOW_BUILD_PLUGIN_DIR) + "/libpushflow_" + plugin + ".so"))
      return false;
  return true;
}
#define SKIP_WITHOUT_SHIPPED_PLUGINS() \
  if (!shipped_plugins_built()) GTEST_SKIP() << "needs the shipped plugins, which this build leaves out"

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
  SKIP_WITHOUT_SHIPPED_PLUGINS();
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

// The shipped zebrapose model's accuracy floor (plugins/loop/zebrapose/README.md).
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

// A small BOP dataset of `images` simulated frames (graphs/make_dataset.pbtxt, seed `seed`) in a fresh temporary
// folder `name`; false (with the run's output as a failure) when the run fails.
bool make_dataset(const std::string& name, int seed, int images, std::string* dataset) {
  *dataset = temp_path(name);
  std::filesystem::remove_all(*dataset);
  const Result made = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/make_dataset.pbtxt --quiet " +
                               "--set executor.seed=" + std::to_string(seed) + " --set bop.num_images=" +
                               std::to_string(images) + " --set bop.output_dir=" + *dataset +
                               " --set driver.step_log=" + *dataset + "/step_log.csv");
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return made.exit_code == 0;
}

// The shipped model on a small test set it never saw (another seed than the training data's): the accuracy floor
// stated in plugins/loop/zebrapose/README.md, RoI from the ground-truth box, 150 PnP iterations.
TEST(Integration, ShippedZebraposeModelMeetsItsAccuracyFloor) {
  std::string dataset;
  ASSERT_TRUE(make_dataset("floor_dataset", 9001, 100, &dataset));
  auto m = run_and_read_metrics("eval_bop_zebrapose.pbtxt --set player.dataset_dir=" + dataset +
                                " --set accuracy.results_csv=" + dataset + "/results.csv");
  EXPECT_GE(metric(m, "accuracy.estimates"), 15.0);
  EXPECT_LT(metric(m, "accuracy.add_mm"), kZebraposeFloorAddMm);
  EXPECT_GT(metric(m, "accuracy.auc_add_thesis"), kZebraposeFloorAuc);
}

// The region tracker in place of the CNN and PnP, and beside them (the CNN at 5 Hz re-seeding it): both push the
// box to the goal with poses of every frame, within a few millimetres.
TEST(Integration, VisionLoopsWithTheRegionTrackerReachTheGoal) {
  for (const char* graph : {"push_vision_region_tracker.pbtxt", "push_vision_hybrid.pbtxt"}) {
    auto m = run_and_read_metrics(graph);
    EXPECT_EQ(metric(m, "world.success"), 1.0) << graph;
    EXPECT_GT(metric(m, "tracker.poses"), 100.0) << graph;
    EXPECT_LT(metric(m, "accuracy.add_mm"), 10.0) << graph;
    EXPECT_GT(metric(m, "tracker.confidence_mean"), 0.7) << graph;
  }
  auto hybrid = run_and_read_metrics("push_vision_hybrid.pbtxt");
  EXPECT_GT(metric(hybrid, "tracker.seeded_by_reseed"), 10.0);
  EXPECT_LT(metric(hybrid, "pnp.frames"), 0.5 * metric(hybrid, "tracker.frames"));  // the CNN on a third of them
}

// The tracker's offline runner on a small test set: one pose per image from a perturbed ground truth, each image a
// sequence of its own.
TEST(Integration, RegionTrackerRunnerScoresEveryImage) {
  std::string dataset;
  ASSERT_TRUE(make_dataset("tracker_dataset", 9002, 60, &dataset));
  auto m = run_and_read_metrics("eval_bop_region_tracker.pbtxt --set player.dataset_dir=" + dataset +
                                " --set accuracy.results_csv=" + dataset + "/results.csv");
  EXPECT_EQ(metric(m, "tracker.sequences"), metric(m, "tracker.frames"));
  EXPECT_GE(metric(m, "accuracy.estimates"), 0.9 * metric(m, "tracker.frames"));
  EXPECT_LT(metric(m, "accuracy.add_mm"), 10.0);
  EXPECT_GT(metric(m, "seed.translation_error_mean_m"), 0.003);  // the seeds were perturbed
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

// The thesis robot's camera: 1280x720 with the ZED's off-centre K (graphs/push_vision_thesis_camera.pbtxt), the CNN
// and PnP reading that K from the frame's camera, PnP's threshold in code-map cells. With push_vision's 8 px instead
// (threshold_cells 0) this run's ADD was 7.9 mm; in cells, about 16 px here, 4.3 mm.
TEST(Integration, VisionLoopAtTheThesisCameraReachesTheGoal) {
  auto m = run_and_read_metrics("push_vision_thesis_camera.pbtxt");
  EXPECT_EQ(metric(m, "world.success"), 1.0);
  EXPECT_LT(metric(m, "vision_error.translation_error_m"), 0.05);
  EXPECT_GT(metric(m, "accuracy.estimates"), 30.0);
  EXPECT_GT(metric(m, "pnp.threshold_px_mean"), 12.0);  // cells of ~14.6 px, not push_vision's 8 px
  EXPECT_LT(metric(m, "accuracy.add_mm"), 6.0);
  EXPECT_GT(metric(m, "accuracy.roi_miou"), 0.5);
}

}  // namespace
}  // namespace pushflow::testing

namespace pushflow::testing {
namespace {

const std::string kTrialsGraph = std::string(PUSHFLOW_SOURCE_DIR) + "/tests/graphs/trials.pbtxt";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Writes graph text to a temporary file; returns its path.
std::string write_graph(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// The python3 exit status of `expression` evaluated on the JSON file at path as d (0 when it is true).
int check_json(const std::string& path, const std::string& expression) {
  const std::string cmd = "python3 -c \"import json,sys; d=json.load(open('" + path + "')); sys.exit(0 if " +
                          expression + " else 1)\"";
  return std::system(cmd.c_str());
}

// Starts `pushflow args` (stdout and stderr into one file) with SIGINT ignored, as a background job of a shell
// script inherits it; once ready(output) is true, sends sig and waits for the exit. A process that does not exit
// within a minute of the signal is killed and reported with exit code -1, as one a signal ended is.
Result signal_when_ready(const std::string& args, const std::function<bool(const std::string&)>& ready, int sig) {
  const std::string out = temp_path("cli_signal_out");
  std::filesystem::remove(out);
  const std::string cmd = "exec " + std::string(PUSHFLOW_BIN) + " " + args + " > " + out + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGINT, SIG_IGN);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  const auto wait_exit = [&](std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      if (waitpid(pid, &status, WNOHANG) == pid) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ready(read_text(out)) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, sig);
  if (!wait_exit(std::chrono::seconds(60))) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return {-1, read_text(out) + "(did not exit after the signal)\n"};
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out)};
}

// A source that never ends (WALL clock, 100 Hz, 2 minutes) into a recorder: the recorder's file exists once the
// run has opened its nodes.
std::string endless_graph(const std::string& recorder_file) {
  return write_graph("cli_endless.pbtxt", "executor { clock: WALL duration_s: 120 }\n"
                     "node { name: \"src\" plugin: \"scalar_source\" param { key: \"rate_hz\" value: \"100\" } "
                     "param { key: \"count\" value: \"0\" } }\n"
                     "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: \"" + recorder_file +
                     "\" } input { port: \"a\" from: \"src.out\" } }\n");
}

TEST(Cli, TrialsApplyDurationNoProfileAndQuietToEveryTrial) {
  // 100 Hz for the file's 1 s is 101 lines; --duration 0.5 makes it 51 in every trial.
  const std::string graph = write_graph("trials_duration.pbtxt",
                                        "executor { clock: SIM seed: 3 duration_s: 1 }\n"
                                        "node { name: \"src\" plugin: \"scalar_source\" param { key: \"rate_hz\" "
                                        "value: \"100\" } param { key: \"count\" value: \"0\" } }\n"
                                        "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: "
                                        "\"/dev/null\" } input { port: \"a\" from: \"src.out\" } }\n");
  const Result r = pushflow("run " + graph + " --trials 2 --duration 0.5 --no-profile --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "rec.lines                                2     51.0000")) << r.output;
  EXPECT_FALSE(contains(r.output, "2/2 trials")) << "--quiet leaves the per-trial progress out\n" << r.output;
  EXPECT_TRUE(contains(r.output, "2 trials, (no sweep)")) << "the summary stays\n" << r.output;
}

// A trial that cannot start after others have finished (here a combination of sweep values that is invalid; in use,
// a file edited during the run) ends the run there, and the finished trials are still tabled and written.
TEST(Cli, ATrialThatCannotStartKeepsTheFinishedOnes) {
  // Each sweep value is valid alone (and so passes the check before the first trial), but the second combination
  // gives test_busy_relay a parameter it does not have.
  const std::string graph = write_graph("trials_bad_value.pbtxt",
                                        "executor { clock: SIM seed: 3 duration_s: 0.1 }\n"
                                        "experiment { sweep { key: \"r.gain\" values: \"2\" values: \"3\" }\n"
                                        "  sweep { key: \"r.plugin\" values: \"scalar_relay\" values: "
                                        "\"test_busy_relay\" } }\n"
                                        "node { name: \"src\" plugin: \"scalar_source\" }\n"
                                        "node { name: \"r\" plugin: \"scalar_relay\" input { port: \"in\" from: "
                                        "\"src.out\" } }\n"
                                        "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: "
                                        "\"/dev/null\" } input { port: \"a\" from: \"r.out\" } }\n");
  const std::string json = temp_path("trials_bad_value.json");
  std::filesystem::remove(json);
  const Result r = pushflow("run " + graph + " --trials 2 --quiet --trials-json " + json);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "trial 3 of 8 could not start")) << r.output;
  EXPECT_TRUE(contains(r.output, "2 trials, r.gain=2 r.plugin=scalar_relay")) << r.output;
  EXPECT_TRUE(contains(read_text(json), "\"seed\": 4")) << read_text(json);
}

TEST(Cli, TrialsWithADifferentSeedGiveDifferentFigures) {
  SKIP_WITHOUT_SHIPPED_PLUGINS();
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/push_mocap.pbtxt";
  const std::string a = temp_path("trials_seed_a.json"), b = temp_path("trials_seed_b.json");
  ASSERT_EQ(pushflow("run " + graph + " --trials 1 --quiet --trials-json " + a).exit_code, 0);
  ASSERT_EQ(pushflow("run " + graph + " --trials 1 --quiet --set executor.seed=4242 --trials-json " + b).exit_code, 0);
  const std::string cmd = "python3 -c \"import json,sys; a=json.load(open('" + a + "')); b=json.load(open('" + b +
                          "')); f=lambda d: d['combinations'][0]['trials'][0]; sys.exit(0 if f(b)['seed']==4242 and "
                          "f(a)['world.episode_duration_s']!=f(b)['world.episode_duration_s'] else 1)\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text(a) << read_text(b);
}

// An override to a field's default value still overrides: seed 0 is trial 1's seed, the SIM clock and --duration 0
// (until every source has finished) replace a WALL graph's clock and duration.
TEST(Cli, OverridesToTheDefaultValueReachTheRun) {
  const std::string graph = write_graph("cli_wall.pbtxt",
                                        "executor { clock: WALL duration_s: 1 seed: 1 }\n"
                                        "node { name: \"src\" plugin: \"scalar_source\" param { key: \"rate_hz\" "
                                        "value: \"10\" } param { key: \"count\" value: \"50\" } }\n"
                                        "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: "
                                        "\"/dev/null\" } input { port: \"a\" from: \"src.out\" } }\n");
  const std::string json = temp_path("trials_seed_0.json");
  const Result trials = pushflow("run " + graph + " --trials 1 --quiet --set executor.seed=0 --set executor.clock=SIM "
                                 "--trials-json " + json);
  ASSERT_EQ(trials.exit_code, 0) << trials.output;
  EXPECT_TRUE(contains(read_text(json), "{\"seed\": 0, \"end\": \"duration\", \"node_errors\": 0, \"rec.lines\": 11}"))
      << read_text(json);  // 1 s of SIM time at 10 Hz
  const Result run = pushflow("run " + graph + " --set executor.clock=SIM --duration 0");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(contains(run.output, "end_of_stream after 4900.0 ms of SIM time")) << run.output;
}

// The documented forms of --set take the text after '=' as the value: a producer's name unquoted; an executor field
// one value, not more graph text.
TEST(Cli, SetTakesTheValueAsText) {
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt";
  const Result from = pushflow("validate " + graph + " --set double.in.from=counter.out");
  EXPECT_EQ(from.exit_code, 0) << from.output;
  const Result more = pushflow("validate " + graph + " --set 'executor.seed=5 clock: WALL duration_s: 2'");
  EXPECT_EQ(more.exit_code, 2) << more.output;
  EXPECT_TRUE(contains(more.output, "--set executor.seed=5 clock: WALL duration_s: 2: executor field 'seed' takes one"))
      << more.output;
}

// A graph path that is a device, a FIFO or a symlink loop is an error (exit 2) naming it, not an endless read,
// a hang or an abort.
TEST(Cli, AGraphThatIsNotARegularFileIsAnError) {
  const std::string loop = temp_path("cli_loop.pbtxt");
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  const std::string fifo = temp_path("cli_fifo.pbtxt");
  std::filesystem::remove(fifo);
  ASSERT_EQ(std::system(("mkfifo " + fifo).c_str()), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/zero", "graph file /dev/zero is not a regular file"},
      {fifo, "graph file " + fifo + " is not a regular file"},
      {loop, "cannot read graph file " + loop + ": Too many levels of symbolic links"},
  };
  for (const auto& [path, message] : cases) {
    const Result r = run_tool("timeout", "20 " + std::string(PUSHFLOW_BIN) + " validate " + path);
    EXPECT_EQ(r.exit_code, 2) << path << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, message)) << r.output;
  }
  std::filesystem::remove(loop);
  std::filesystem::remove(fifo);
}

TEST(Cli, TrialsRefuseProfileAndTraceNamingTheFlag) {
  for (const std::string flag : {"--profile", "--trace"}) {
    const Result r = pushflow("run " + kTrialsGraph + " --trials 2 " + flag + " " + temp_path("trials_profile.json"));
    EXPECT_EQ(r.exit_code, 1) << flag << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "pushflow run: " + flag + " is for one run, not --trials")) << r.output;
    EXPECT_FALSE(contains(r.output, "trials, src.count=")) << "nothing ran\n" << r.output;
  }
}

// A bad sweep value is found by validate and before the first trial, named with the sweep's file:line; nothing runs.
TEST(Cli, ABadSweepValueIsRefusedByValidateAndBeforeAnyTrial) {
  const std::string graph = write_graph("trials_bad_sweep.pbtxt",
                                        "executor { clock: SIM seed: 1 }\n"
                                        "experiment {\n"
                                        "  sweep { key: \"src.count\" values: \"3\" values: \"abc\" }\n"
                                        "}\n"
                                        "node { name: \"src\" plugin: \"scalar_source\" }\n"
                                        "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: "
                                        "\"/dev/null\" } input { port: \"a\" from: \"src.out\" } }\n");
  const std::string expected = graph + ":3: experiment sweep src.count=abc: node 'src': parameter 'count'";
  for (const std::string& command : {"validate " + graph, "run " + graph + " --trials 1"}) {
    const Result r = pushflow(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, expected)) << command << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "trials,")) << r.output;  // no trial ran
  }
}

// A loop whose camera publishes nothing (world.camera_hz=0) used to run in silence: the run now warns, naming the
// node that never ran and its empty input.
TEST(Cli, ARunWarnsOfNodesThatNeverRanNamingTheirEmptyInput) {
  SKIP_WITHOUT_SHIPPED_PLUGINS();
  const std::string run = "run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/push_vision.pbtxt --duration 1 --quiet";
  const Result r = pushflow(run + " --set world.camera_hz=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: node 'roi' never ran: nothing came on input 'image' (from world.image)"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "warning: nor did the nodes downstream: accuracy, codes, pnp, vision_error"))
      << r.output;
  const Result camera = pushflow(run);
  ASSERT_EQ(camera.exit_code, 0) << camera.output;
  EXPECT_FALSE(contains(camera.output, "never ran")) << camera.output;
}

TEST(Cli, TrialsSetOfASweptParameterFixesTheSweepOrIsRefused) {
  const Result one = pushflow("run " + kTrialsGraph + " --trials 2 --set src.count=6");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_TRUE(contains(one.output, "pushflow run: --set fixes the sweep of src.count (5 | 7) to src.count=6"))
      << one.output;
  EXPECT_TRUE(contains(one.output, "2 trials, src.count=6\n")) << one.output;
  EXPECT_TRUE(contains(one.output, "rec.lines                                2      6.0000")) << one.output;
  EXPECT_FALSE(contains(one.output, "src.count=5")) << one.output;
  EXPECT_FALSE(contains(one.output, "src.count=7")) << one.output;

  // Two keys swept together: a value of the sweep picks that value for both; any other value is refused.
  const std::string graph = write_graph("trials_two_keys.pbtxt",
                                        "executor { clock: SIM seed: 1 }\n"
                                        "experiment { sweep { key: \"a.count\" key: \"b.count\" values: \"3\" "
                                        "values: \"4\" } }\n"
                                        "node { name: \"a\" plugin: \"scalar_source\" }\n"
                                        "node { name: \"b\" plugin: \"scalar_source\" }\n"
                                        "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: "
                                        "\"/dev/null\" } input { port: \"a\" from: \"a.out\" } "
                                        "input { port: \"b\" from: \"b.out\" } }\n");
  const Result picked = pushflow("run " + graph + " --trials 1 --set a.count=4");
  ASSERT_EQ(picked.exit_code, 0) << picked.output;
  EXPECT_TRUE(contains(picked.output, "1 trials, a.count=4 b.count=4\n")) << picked.output;
  const Result refused = pushflow("run " + graph + " --trials 1 --set a.count=9");
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_TRUE(contains(refused.output, "--set a.count=9: the graph's experiment sweeps a.count, b.count together "
                                       "over 3 | 4"))
      << refused.output;
  const Result both = pushflow("run " + graph + " --trials 1 --set a.count=9 --set b.count=2");
  ASSERT_EQ(both.exit_code, 0) << both.output;
  EXPECT_TRUE(contains(both.output, "1 trials, a.count=9 b.count=2\n")) << both.output;
}

// A figure a trial did not record (the estimator never became ready, so there is no time to ready) is counted as
// missing, and the mean, min and max are over the trials that have it.
TEST(Cli, TrialsCountAMissingFigureApartFromTheMean) {
  SKIP_WITHOUT_SHIPPED_PLUGINS();
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/push_mocap.pbtxt --trials 5 "
                            "--quiet --set executor.duration_s=6 --set world.pose_noise_m=0.022");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The header names the columns (their widths follow the longest metric name).
  bool header = false;
  std::istringstream header_lines(r.output);
  for (std::string line; std::getline(header_lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> w{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
    header = header || w == std::vector<std::string>{"metric", "n", "mean", "std", "min", "max", "missing"};
  }
  EXPECT_TRUE(header) << r.output;
  std::istringstream lines(r.output);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("estimator.time_to_ready_s", 0) != 0) continue;
    ++rows;
    std::istringstream row(line.substr(std::string("estimator.time_to_ready_s").size()));
    int n = -1, missing = -1;
    std::string mean, sd, min, max;
    row >> n >> mean >> sd >> min >> max >> missing;
    EXPECT_EQ(n + missing, 5) << line;
    if (n > 0) {
      EXPECT_GE(std::stod(min), 0.0) << "a marker was averaged in: " << line;
    }
  }
  EXPECT_EQ(rows, 2) << r.output;  // one per goal
  EXPECT_TRUE(contains(r.output, "5 trials, world.goal=5,0")) << r.output;
  // This noise leaves the estimator unready in some of these trials: the case the column is for.
  EXPECT_FALSE(contains(r.output, "estimator.time_to_ready_s                     5")) << r.output;
}

TEST(Cli, OutputPathsAreCheckedBeforeTheRun) {
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt --duration 1";
  const std::string folder = std::filesystem::temp_directory_path().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + graph + " --profile /nonexistent_folder/p.json",
       "pushflow run: --profile /nonexistent_folder/p.json: folder /nonexistent_folder does not exist"},
      {"run " + graph + " --trace /nonexistent_folder/t.json",
       "pushflow run: --trace /nonexistent_folder/t.json: folder /nonexistent_folder does not exist"},
      {"run " + graph + " --trace " + folder, "pushflow run: --trace " + folder + ": is a folder, not a file"},
      {"run " + kTrialsGraph + " --trials 2 --trials-json /nonexistent_folder/j.json",
       "pushflow run: --trials-json /nonexistent_folder/j.json: folder /nonexistent_folder does not exist"},
      {"run " + graph + " --trials-json " + temp_path("j.json"), "pushflow run: --trials-json needs --trials N"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = pushflow(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, message)) << args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "counter -> double")) << "the graph ran\n" << r.output;
    EXPECT_FALSE(contains(r.output, "trials, src.count")) << "the trials ran\n" << r.output;
  }
}

// Into a file (not a terminal) the progress is no carriage-return bar redrawn twice a second.
TEST(Cli, ProgressIntoAFileHasNoCarriageReturns) {
  const Result r = pushflow("run " + std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt "
                            "--set executor.clock=WALL --duration 1.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "counter -> double")) << r.output;
  EXPECT_FALSE(contains(r.output, "\r")) << r.output;
}

// Off a terminal, --trials reports the first trial, then a line at most every 10 s, and the last: 300 short trials
// give a handful of lines, not 300.
TEST(Cli, TrialsProgressIntoAFileIsRare) {
  const Result r = pushflow("run " + kTrialsGraph + " --trials 150");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  size_t lines = 0;
  for (size_t at = r.output.find("/300 trials,"); at != std::string::npos; at = r.output.find("/300 trials,", at + 1))
    ++lines;
  EXPECT_TRUE(contains(r.output, "300/300 trials,")) << r.output;
  EXPECT_GE(lines, 2u) << r.output;
  EXPECT_LE(lines, 6u) << r.output;
  EXPECT_FALSE(contains(r.output, "\r")) << r.output;
}

TEST(Cli, SigtermAndSigintStopARunThatStillWritesItsFiles) {
  for (const auto& [sig, code, name] : {std::tuple{SIGTERM, 143, "SIGTERM"}, std::tuple{SIGINT, 130, "SIGINT"}}) {
    const std::string recorded = temp_path("cli_signal_rec.txt"), profile = temp_path("cli_signal_profile.json"),
                      trace = temp_path("cli_signal_trace.json");
    for (const auto& f : {recorded, profile, trace}) std::filesystem::remove(f);
    const Result r = signal_when_ready(
        "run " + endless_graph(recorded) + " --profile " + profile + " --trace " + trace,
        [&recorded](const std::string&) { return std::filesystem::exists(recorded); }, sig);
    EXPECT_EQ(r.exit_code, code) << name << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, std::string("pushflow run: stopped by ") + name)) << r.output;
    EXPECT_TRUE(contains(r.output, "src.out -> rec.a")) << "the table\n" << r.output;
    EXPECT_FALSE(read_lines(profile).empty()) << name;
    EXPECT_FALSE(read_lines(trace).empty()) << name;
  }
}

TEST(Cli, SignalsStopTrialsKeepingTheFinishedOnes) {
  for (const auto& [sig, code, name] : {std::tuple{SIGINT, 130, "SIGINT"}, std::tuple{SIGTERM, 143, "SIGTERM"}}) {
    const std::string json = temp_path("trials_signal.json");
    std::filesystem::remove(json);
    const Result r = signal_when_ready(
        "run " + kTrialsGraph + " --trials 1000000 --trials-json " + json,
        [](const std::string& out) { return contains(out, "/2000000 trials"); }, sig);
    EXPECT_EQ(r.exit_code, code) << name << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, std::string("pushflow run: stopped by ") + name + " after ")) << r.output;
    EXPECT_TRUE(contains(r.output, "trials, src.count=5\n")) << "the table\n" << r.output;
    EXPECT_TRUE(contains(r.output, "\nrec.lines ")) << r.output;
    EXPECT_EQ(check_json(json, "d['stopped_by']=='" + std::string(name) + "' and d['trials_finished']>=1 and "
                               "d['trials_finished']==sum(len(c['trials']) for c in d['combinations']) and "
                               "all(t['end']=='end_of_stream' for c in d['combinations'] for t in c['trials'])"),
              0)
        << read_text(json);
  }
}

// Memory running out (here under a virtual memory limit a little above what a small graph needs) ends the verb
// with exit 3 and "out of memory", not an abort. The graph is under the node and file size limits.
TEST(Cli, OutOfMemoryExitsThreeWithAMessage) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizers reserve far more address space than any limit this test sets";
#endif
  const std::string small = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/sample_chain.pbtxt";
  const auto validate_under = [](int64_t limit_kb, const std::string& graph) {
    return run_tool("sh -c 'ulimit -v " + std::to_string(limit_kb) + "; exec " + PUSHFLOW_BIN + " validate " + graph +
                        "'",
                    "");
  };
  // The smallest limit (to 1 MiB) under which this build validates a small graph.
  int64_t fails = 4 * 1024, works = 4 * 1024 * 1024;
  if (validate_under(works, small).exit_code != 0) GTEST_SKIP() << "this build does not start under 4 GiB";
  while (works - fails > 1024) {
    const int64_t mid = (works + fails) / 2;
    (validate_under(mid, small).exit_code == 0 ? works : fails) = mid;
  }
  // 9991 nodes with long names in a 7 MB file: tens of MiB more than the small graph.
  std::ofstream big(temp_path("cli_big.pbtxt"));
  big << "node { name: \"src\" plugin: \"scalar_source\" }\n";
  const std::string pad(600, 'x');
  for (int i = 0; i < 9990; ++i)
    big << "node { name: \"r" << i << "_" << pad << "\" plugin: \"scalar_relay\" input { port: \"in\" from: "
        << "\"src.out\" } }\n";
  big.close();
  const Result r = validate_under(works + 12 * 1024, temp_path("cli_big.pbtxt"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "pushflow: out of memory")) << r.output;
  EXPECT_EQ(pushflow("validate " + temp_path("cli_big.pbtxt")).exit_code, 0) << "valid without the limit";
}

// Files named by parameters: a folder is named as one, with the parameter; the shipped dynamics model records the
// step it was trained at, and mppi refuses another.
TEST(Cli, ModelParametersNamingAFolderOrAnotherStepAreRefusedAtOpen) {
  SKIP_WITHOUT_SHIPPED_PLUGINS();
  const std::string graph = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/push_mocap.pbtxt --duration 0.1 --quiet";
  const std::string folder = std::filesystem::temp_directory_path().string();
  const Result model = pushflow("run " + graph + " --set mppi.model=" + folder);
  EXPECT_EQ(model.exit_code, 3) << model.output;
  EXPECT_TRUE(contains(model.output, "node 'mppi' (plugin 'mppi') failed to open: parameter model: " + folder +
                                         ": is a folder, not a file"))
      << model.output;
  const Result step = pushflow("run " + graph + " --set mppi.dt_s=0.05");
  EXPECT_EQ(step.exit_code, 3) << step.output;
  EXPECT_TRUE(contains(step.output, "parameter dt_s is 0.05 s, but the model ")) << step.output;
  EXPECT_TRUE(contains(step.output, "pnn_box.pnn was trained at a step of 0.1 s")) << step.output;
}

TEST(Cli, HelpDocumentsSignalsAndExitCodes) {
  const Result r = pushflow("--help");
  EXPECT_TRUE(contains(r.output, "out of memory")) << r.output;
  EXPECT_TRUE(contains(r.output, "143 stopped by SIGTERM")) << r.output;
  const Result run = pushflow("run --help");
  EXPECT_TRUE(contains(run.output, "--profile and --trace are refused")) << run.output;
}

}  // namespace
}  // namespace pushflow::testing
