// End to end: graphs/make_dataset.pbtxt run through the pushflow CLI (sim_world -> bop_writer, push_driver closing the
// loop), kept small (tens of frames); then the dataset and the step log are read back and checked.
#include "bop_dataset_check_for_test.h"

#include <pushflow/assets.h>
#include <pnn/step_log.h>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

}  // namespace

TEST(MakeDatasetGraph, WritesASmallSelfConsistentDatasetAndStepLogThroughTheCli) {
  if (!fs::exists(PUSHFLOW_PLUGIN_DIR "/libpushflow_sim_world.so")) GTEST_SKIP() << "sim_world plugin not built";
  const fs::path dir = fs::temp_directory_path() / ("make_dataset_graph_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr int kImages = 24;
  const std::string command = "cd '" + dir.string() + "' && '" + PUSHFLOW_CLI + "' run '" PUSHFLOW_SOURCE_DIR
                              "/graphs/make_dataset.pbtxt' --set bop.num_images=" + std::to_string(kImages) +
                              " > run.log 2>&1";
  const int rc = std::system(command.c_str());
  ASSERT_EQ(rc, 0) << command << "\n" << read_text(dir / "run.log");

  const fs::path root = dir / "dataset";
  pushflow::object_model::TriangleMesh mesh;
  ASSERT_TRUE(pushflow::object_model::read_ply_mesh(pushflow::asset_path("obj_000001.ply"), 0.001, &mesh).ok());
  int test_images = 0;
  const int checked = bop_test::check_bop_dataset(root, mesh, /*bbox_tolerance_px=*/2.0, [&](const bop_test::ImageEntry& e) {
    test_images += e.split == "test";
    const double visib_fract = (*e.info)["visib_fract"].number;
    EXPECT_GE(visib_fract, e.split == "train" ? 0.2 : 0.1);
    // The renderer's visible mask lies inside the model rasterized at the written pose: the pose, the camera mounting
    // and K agree with what the renderer drew (up to a pixel at the edges).
    Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
    T_C_O.linear() = e.R_m2c;
    T_C_O.translation() = e.t_m2c_mm / 1000.0;
    pushflow::camera::PinholeCamera K;
    const std::vector<double> k = (*e.camera)["cam_K"].numbers();
    K.width = e.mask.cols;
    K.height = e.mask.rows;
    K.fx = k[0];
    K.cx = k[2];
    K.fy = k[4];
    K.cy = k[5];
    const cv::Mat canvas = pushflow::bop::rasterize_silhouette(mesh, T_C_O, K);
    cv::Mat raster = canvas(cv::Rect(K.width, K.height, K.width, K.height));
    cv::dilate(raster, raster, cv::Mat::ones(3, 3, CV_8UC1));
    const double visible = cv::countNonZero(e.mask_visib);
    EXPECT_GE(cv::countNonZero(e.mask_visib & raster), 0.99 * visible);
  });
  EXPECT_EQ(checked, kImages);
  EXPECT_GE(test_images, 3);  // 80/20 per manoeuvre: 4 or 5 of 24
  EXPECT_LE(test_images, 6);
  EXPECT_TRUE(bop_test::python_json_accepts(root));

  std::vector<pushflow::pnn::Trajectory> trajectories;
  const pushflow::Status read = pushflow::pnn::read_step_logs({(root / "step_log.csv").string()}, 0.1, &trajectories);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_FALSE(trajectories.empty());
  int steps = 0;
  for (const auto& trajectory : trajectories) {
    steps += trajectory.steps();
    for (int k = 1; k < trajectory.steps(); ++k) EXPECT_NEAR(trajectory.t_s[k] - trajectory.t_s[k - 1], 0.1, 1e-3);
    EXPECT_LE(trajectory.controls.row(0).maxCoeff(), 0.6f + 1e-6f);
    EXPECT_LE(trajectory.controls.row(1).cwiseAbs().maxCoeff(), 1.0f + 1e-6f);
  }
  EXPECT_GE(steps, 10);
  fs::remove_all(dir);
}
