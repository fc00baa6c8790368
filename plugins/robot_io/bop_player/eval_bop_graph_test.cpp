// End to end through the CLI: graphs/make_dataset.pbtxt writes a small dataset, graphs/eval_bop.pbtxt plays its test
// split through pose_to_bbox (ground-truth RoI) -> render_codes (the ground-truth ablation) -> pnp -> pose_accuracy,
// and pushflow-pose-metrics scores the results CSV against the dataset's ground truth, scene by scene.
#include <pose_metrics/bop_ground_truth.h>
#include <pose_metrics/bop_results.h>
#include <pose_metrics/model_points.h>
#include <pose_metrics/pose_evaluation.h>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace pushflow::pose_metrics;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

int run(const fs::path& dir, const std::string& command, const std::string& log) {
  return std::system(("cd '" + dir.string() + "' && " + command + " > " + log + " 2>&1").c_str());
}

}  // namespace

TEST(EvalBopGraph, RenderCodesOnATestSplitGivesSmallAddAndAScorableCsv) {
  if (!fs::exists(PUSHFLOW_PLUGIN_DIR "/libpushflow_sim_world.so")) GTEST_SKIP() << "sim_world plugin not built";
  const fs::path dir = fs::temp_directory_path() / ("eval_bop_graph_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cli = std::string("'") + PUSHFLOW_CLI + "'";
  const std::string make = cli + " run '" PUSHFLOW_SOURCE_DIR "/graphs/make_dataset.pbtxt' --set bop.num_images=30";
  ASSERT_EQ(run(dir, make, "make.log"), 0) << make << "\n" << read_text(dir / "make.log");

  const std::string eval = cli + " run '" PUSHFLOW_SOURCE_DIR "/graphs/eval_bop.pbtxt' --set player.dataset_dir=" +
                           (dir / "dataset").string() + " --set accuracy.results_csv=" + (dir / "results.csv").string();
  ASSERT_EQ(run(dir, eval, "eval.log"), 0) << eval << "\n" << read_text(dir / "eval.log");
  const std::string eval_log = read_text(dir / "eval.log");
  EXPECT_NE(eval_log.find("bop_player: split 'test' done"), std::string::npos) << eval_log;

  // One row per test image, with the dataset's own scene and image ids.
  std::vector<BopResult> results;
  const pushflow::Status read = read_bop_results_file((dir / "results.csv").string(), &results);
  ASSERT_TRUE(read.ok()) << read.message();
  std::set<std::pair<int, int>> rows, images;
  for (const BopResult& r : results) rows.insert({r.scene_id, r.im_id});
  EXPECT_EQ(rows.size(), results.size()) << "one row per image";
  std::vector<fs::path> scenes;
  for (const auto& entry : fs::directory_iterator(dir / "dataset" / "test")) scenes.push_back(entry.path());
  ASSERT_FALSE(scenes.empty());
  for (const fs::path& scene : scenes) {
    std::vector<GtPose> gt;
    ASSERT_TRUE(read_scene_gt((scene / "scene_gt.json").string(), &gt).ok());
    for (const GtPose& g : gt) images.insert({std::stoi(scene.filename().string()), g.im_id});
  }
  EXPECT_GE(images.size(), 3u);
  EXPECT_EQ(rows, images);

  // pushflow-pose-metrics scores each scene; render_codes is near perfect, so ADD is a few millimetres.
  int targets = 0, estimated = 0;
  double add_sum_mm = 0.0;
  for (const fs::path& scene : scenes) {
    const fs::path summary = dir / ("summary_" + scene.filename().string() + ".json");
    const std::string score = std::string("'") + PUSHFLOW_POSE_METRICS_CLI + "' --results " +
                              (dir / "results.csv").string() + " --scene-gt " + (scene / "scene_gt.json").string() +
                              " --model " + (dir / "dataset/models/obj_000001.ply").string() + " --models-info " +
                              (dir / "dataset/models/models_info.json").string() + " --summary " + summary.string();
    ASSERT_EQ(run(dir, score, "score.log"), 0) << score << "\n" << read_text(dir / "score.log");
    google::protobuf::Struct json;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(read_text(summary), &json).ok()) << read_text(summary);
    const auto& f = json.fields();
    const int scene_targets = static_cast<int>(f.at("targets").number_value());
    const int scene_estimated = static_cast<int>(f.at("estimated").number_value());
    EXPECT_EQ(scene_estimated, scene_targets) << read_text(summary);
    EXPECT_EQ(f.at("recall_add_0.1d").number_value(), 1.0) << read_text(summary);
    targets += scene_targets;
    estimated += scene_estimated;
    add_sum_mm += f.at("add_mean_mm").number_value() * scene_estimated;
    std::cout << read_text(dir / "score.log");
  }
  ASSERT_GT(estimated, 0);
  const double add_mean_mm = add_sum_mm / estimated;
  EXPECT_LT(add_mean_mm, 10.0);
  EXPECT_EQ(estimated, targets);
  std::cout << "mean ADD over " << estimated << " test images: " << add_mean_mm << " mm\n";
  // The run's own figure (pose_accuracy's add_mm, printed with the run's metrics) agrees with the tool's.
  const size_t at = eval_log.find("accuracy.add_mm");
  ASSERT_NE(at, std::string::npos) << eval_log;
  const double run_add_mm = std::stod(eval_log.substr(at + std::string("accuracy.add_mm").size()));
  EXPECT_NEAR(run_add_mm, add_mean_mm, 1e-3 + 1e-3 * add_mean_mm);
  fs::remove_all(dir);
}

// The learned-CNN variant differs in one node; it must stay a valid graph (it runs once a model card is trained).
TEST(EvalBopGraph, ZebraPoseVariantValidates) {
  if (!fs::exists(PUSHFLOW_PLUGIN_DIR "/libpushflow_zebrapose.so")) GTEST_SKIP() << "zebrapose plugin not built";
  const fs::path dir = fs::temp_directory_path();
  const std::string validate =
      std::string("'") + PUSHFLOW_CLI + "' validate '" PUSHFLOW_SOURCE_DIR "/graphs/eval_bop_zebrapose.pbtxt'";
  const std::string log = "eval_bop_validate_" + std::to_string(::getpid()) + ".log";
  EXPECT_EQ(run(dir, validate, log), 0) << validate << "\n" << read_text(dir / log);
  fs::remove(dir / log);
}
