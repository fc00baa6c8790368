// Tests of the BOP dataset writer: JSON text, PLY reading, silhouettes and GT info, the frame selector, and a small
// dataset written from synthetic frames and read back to check it is self-consistent.
#include "bop_dataset_check_for_test.h"
#include "bop_dataset_writer.h"
#include "bop_writer_node.h"
#include "frame_selector.h"
#include "gt_annotation.h"
#include "json_writer.h"
#include "model_info.h"

#include <gtest/gtest.h>
#include <pose_metrics/bop_ground_truth.h>
#include <pushflow/testing/fake_process_context.h>
#include <camera/pinhole_camera.h>
#include <object_model/triangle_mesh.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace pushflow::bop;
using bop_test::JsonReaderForTest;
using bop_test::JsonValue;
using bop_test::project;
using bop_test::read_json;

namespace {

// ------------------------------------------------------------------------------------------------------------
// Test fixtures: a box model like the project's (490 x 330 x 365 mm, centred), a camera, synthetic frames.

constexpr double kBoxX = 490, kBoxY = 330, kBoxZ = 365;

// A scratch folder under the system temp dir, removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() / ("bop_writer_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

// Writes a textured-box PLY (quads, normals, uv like an exported model) and its texture beside it.
std::string write_box_ply(const fs::path& dir, bool with_texture = true) {
  const double hx = kBoxX / 2, hy = kBoxY / 2, hz = kBoxZ / 2;
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? hx : -hx, i & 2 ? hy : -hy, i & 4 ? hz : -hz);
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::ofstream ply(dir / "box.ply");
  ply << "ply\nformat ascii 1.0\n";
  if (with_texture) ply << "comment TextureFile box_texture.png\n";
  ply << "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
      << "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& c : corners) ply << c.x() << " " << c.y() << " " << c.z() << " 0 0 1 0.5 0.5\n";
  for (const auto& f : faces) ply << "4 " << f[0] << " " << f[1] << " " << f[2] << " " << f[3] << "\n";
  ply.close();
  if (with_texture) cv::imwrite((dir / "box_texture.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(0, 128, 255)));
  return (dir / "box.ply").string();
}

pushflow::camera::PinholeCamera test_camera() {
  pushflow::camera::PinholeCamera K;
  K.width = 160;
  K.height = 90;
  K.fx = K.fy = 65.2;
  K.cx = 80;
  K.cy = 45;
  return K;
}

// Camera looking along world +x (camera z = W x, camera x = -W y, camera y = -W z), at height 0.5 m.
Eigen::Isometry3d camera_at(double x_m, double y_m, double yaw_rad) {
  Eigen::Matrix3d R_R_C;
  R_R_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  T_W_C.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_R_C;
  T_W_C.translation() = Eigen::Vector3d(x_m, y_m, 0.5);
  return T_W_C;
}

Eigen::Isometry3d box_at(double x_m, double y_m, double yaw_rad) {
  Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
  T_W_O.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_O.translation() = Eigen::Vector3d(x_m, y_m, kBoxZ / 2000.0);
  return T_W_O;
}

// A synthetic render: the box's silhouette as the visible mask, minus an occluding bar over the bottom rows (like a
// bumper); depth = the camera-frame depth of the box centre on the box, 3 m elsewhere.
BopFrame render_frame_for_test(const pushflow::object_model::TriangleMesh& mesh, const Eigen::Isometry3d& T_W_C, const Eigen::Isometry3d& T_W_O,
                               int occluded_rows) {
  BopFrame frame;
  frame.K = test_camera();
  frame.T_W_C = T_W_C;
  frame.T_W_O = T_W_O;
  const Eigen::Isometry3d T_C_O = T_W_C.inverse() * T_W_O;
  const cv::Mat canvas = rasterize_silhouette(mesh, T_C_O, frame.K);
  const cv::Rect image(frame.K.width, frame.K.height, frame.K.width, frame.K.height);
  frame.visible_mask = canvas(image).clone();
  if (occluded_rows > 0) {
    frame.visible_mask.rowRange(frame.K.height - occluded_rows, frame.K.height).setTo(0);
  }
  frame.depth_m = cv::Mat(frame.K.height, frame.K.width, CV_32FC1, cv::Scalar(3.0f));
  frame.depth_m.setTo(static_cast<float>(T_C_O.translation().z()), frame.visible_mask);
  frame.rgb = cv::Mat(frame.K.height, frame.K.width, CV_8UC3, cv::Scalar(10, 200, 30));
  frame.rgb.setTo(cv::Scalar(200, 100, 50), frame.visible_mask);
  return frame;
}

}  // namespace

// ------------------------------------------------------------------------------------------------------------

TEST(JsonWriter, WritesNestedObjectsAndArraysThatReadBack) {
  JsonWriter w;
  w.begin_object().key("a").value(1.5).key("list").number_array({1.0, -2.25, 1e-9}).key("s").value("q\"uo\\te\n");
  w.key("n").value(int64_t{-42}).key("empty").begin_object().end_object().key("ok").value(true).end_object();
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w.complete());
  JsonValue v;
  ASSERT_TRUE(JsonReaderForTest(w.str()).parse(&v)) << w.str();
  EXPECT_DOUBLE_EQ(v["a"].number, 1.5);
  EXPECT_EQ(v["list"].numbers(), (std::vector<double>{1.0, -2.25, 1e-9}));
  EXPECT_EQ(v["s"].text, "q\"uo\\te\n");
  EXPECT_EQ(v["n"].number, -42);
  EXPECT_EQ(v["empty"].kind, JsonValue::kObject);
  EXPECT_TRUE(v["ok"].boolean);
}

TEST(JsonWriter, NumbersRoundTripExactly) {
  const double values[] = {0.1, 1.0 / 3.0, 260.8335, -1e-300, 123456789.123456789};
  for (double x : values) {
    JsonWriter w;
    w.value(x);
    EXPECT_EQ(std::strtod(w.str().c_str(), nullptr), x) << w.str();
  }
}

TEST(JsonWriter, NonFiniteNumbersAndBrokenNestingMarkFailure) {
  JsonWriter nan_writer;
  nan_writer.begin_array().value(std::nan("")).end_array();
  EXPECT_FALSE(nan_writer.ok());
  EXPECT_EQ(nan_writer.str(), "[null]");

  JsonWriter no_key;
  no_key.begin_object().value(1.0);
  EXPECT_FALSE(no_key.ok());
}

// Reads the test box through the project's PLY reader, in metres.
pushflow::object_model::TriangleMesh read_box_mesh(const fs::path& dir) {
  pushflow::object_model::TriangleMesh mesh;
  EXPECT_TRUE(pushflow::object_model::read_ply_mesh(write_box_ply(dir), 0.001, &mesh).ok());
  return mesh;
}

TEST(ModelInfo, BoxDiameterIsItsSpaceDiagonalAndExtentIsItsSize) {
  TempDir dir("model_info");
  std::vector<Eigen::Vector3d> vertices_mm;
  for (const auto& v : read_box_mesh(dir.path).vertices_m) vertices_mm.push_back(1000 * v);
  const ModelInfo info = compute_model_info(vertices_mm);
  EXPECT_NEAR(info.diameter, std::sqrt(kBoxX * kBoxX + kBoxY * kBoxY + kBoxZ * kBoxZ), 1e-3);
  EXPECT_NEAR(info.min.x(), -kBoxX / 2, 1e-6);
  EXPECT_NEAR(info.min.z(), -kBoxZ / 2, 1e-6);
  EXPECT_NEAR(info.size.y(), kBoxY, 1e-6);
}

TEST(ModelInfo, TextureFileComesFromThePlyHeader) {
  TempDir dir("texture");
  std::string name;
  ASSERT_TRUE(read_ply_texture_file(write_box_ply(dir.path, /*with_texture=*/true), &name).ok());
  EXPECT_EQ(name, "box_texture.png");
  ASSERT_TRUE(read_ply_texture_file(write_box_ply(dir.path, /*with_texture=*/false), &name).ok());
  EXPECT_EQ(name, "");
  const pushflow::Status missing = read_ply_texture_file((dir.path / "missing.ply").string(), &name);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("missing.ply"), std::string::npos) << missing.message();
}

TEST(Silhouette, FrontFacingBoxCoversItsProjectedRectangle) {
  TempDir dir("silhouette");
  const pushflow::object_model::TriangleMesh mesh = read_box_mesh(dir.path);
  const pushflow::camera::PinholeCamera K = test_camera();
  // Box 1 m straight ahead, seen face-on: its near face (y-z extent, at z = 1000 - 245 mm) bounds the silhouette.
  const Eigen::Isometry3d T_C_O = camera_at(0, 0, 0).inverse() * box_at(1.0, 0.0, 0.0);
  const cv::Mat canvas = rasterize_silhouette(mesh, T_C_O, K);
  ASSERT_EQ(canvas.size(), cv::Size(3 * K.width, 3 * K.height));

  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& v : mesh.vertices_m) {
    const Eigen::Vector2d uv = project(K, T_C_O * v);
    lo = lo.cwiseMin(uv);
    hi = hi.cwiseMax(uv);
  }
  const std::array<int, 4> box = bop_bbox_of(canvas, {K.width, K.height});
  EXPECT_NEAR(box[0], lo.x(), 1.0);
  EXPECT_NEAR(box[1], lo.y(), 1.0);
  EXPECT_NEAR(box[0] + box[2], hi.x(), 1.0);
  EXPECT_NEAR(box[1] + box[3], hi.y(), 1.0);
  // Filled pixels: those whose centres fall inside, plus the boundary row and column that OpenCV includes.
  const double area = (hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1);
  EXPECT_NEAR(cv::countNonZero(canvas), area, 0.1 * area);
}

TEST(Silhouette, ModelBehindTheCameraRendersNothingAndOneStraddlingItStaysBounded) {
  TempDir dir("behind");
  const pushflow::object_model::TriangleMesh mesh = read_box_mesh(dir.path);
  const pushflow::camera::PinholeCamera K = test_camera();
  const Eigen::Isometry3d behind = camera_at(0, 0, 0).inverse() * box_at(-2.0, 0.0, 0.0);
  EXPECT_EQ(cv::countNonZero(rasterize_silhouette(mesh, behind, K)), 0);
  // The camera inside the box: every direction through the lower half sees it; no crash, the canvas stays sane.
  const Eigen::Isometry3d around = camera_at(0, 0, 0).inverse() * box_at(0.1, 0.0, 0.0);
  const cv::Mat canvas = rasterize_silhouette(mesh, around, K);
  EXPECT_GT(cv::countNonZero(canvas), 0);
}

TEST(GtInfo, OcclusionAndTruncationFollowBopDefinitions) {
  const pushflow::camera::PinholeCamera K = test_camera();
  // A 40 x 20 px silhouette whose left 10 columns lie outside the image (x from -10 to 29).
  cv::Mat canvas = cv::Mat::zeros(3 * K.height, 3 * K.width, CV_8UC1);
  canvas(cv::Rect(K.width - 10, K.height + 30, 40, 20)).setTo(255);
  // Visible: the in-image part (30 columns) minus an occluder over its bottom 5 rows.
  cv::Mat visible = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  visible(cv::Rect(0, 30, 30, 15)).setTo(255);
  // No depth on 4 pixels of the silhouette.
  cv::Mat depth(K.height, K.width, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(0, 30, 2, 2)).setTo(0.0f);

  cv::Mat full;
  const GtInfo info = compute_gt_info(canvas, visible, depth, &full);
  EXPECT_EQ(info.px_count_all, 40 * 20);
  EXPECT_EQ(info.px_count_visib, 30 * 15);
  EXPECT_EQ(info.px_count_valid, 30 * 20 - 4);
  EXPECT_DOUBLE_EQ(info.visib_fract, 450.0 / 800.0);
  EXPECT_EQ(info.bbox_obj, (std::array<int, 4>{-10, 30, 39, 19}));
  EXPECT_EQ(info.bbox_visib, (std::array<int, 4>{0, 30, 29, 14}));
  EXPECT_EQ(cv::countNonZero(full), 30 * 20);

  // Nothing visible: boxes are -1 as in BOP.
  const GtInfo hidden = compute_gt_info(canvas, cv::Mat::zeros(K.height, K.width, CV_8UC1), depth, nullptr);
  EXPECT_EQ(hidden.visib_fract, 0.0);
  EXPECT_EQ(hidden.bbox_obj, (std::array<int, 4>{-1, -1, -1, -1}));
}

TEST(GtInfo, VisiblePixelsOutsideTheRasterizedSilhouetteJoinIt) {
  const pushflow::camera::PinholeCamera K = test_camera();
  cv::Mat canvas = cv::Mat::zeros(3 * K.height, 3 * K.width, CV_8UC1);
  canvas(cv::Rect(K.width + 10, K.height + 10, 10, 10)).setTo(255);
  cv::Mat visible = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  visible(cv::Rect(10, 10, 11, 10)).setTo(255);  // one column wider than the raster (renderer edge differences)
  cv::Mat full;
  const GtInfo info = compute_gt_info(canvas, visible, cv::Mat(), &full);
  EXPECT_EQ(info.px_count_all, 110);
  EXPECT_LE(info.visib_fract, 1.0);
  EXPECT_EQ(cv::countNonZero(visible & ~full), 0);
}

TEST(DepthPng, ConvertsMetresToScaledMillimetresAndZeroesWhatDoesNotFit) {
  cv::Mat depth = (cv::Mat_<float>(1, 5) << 0.0f, 1.2345f, 6.5f, 7.0f, std::nanf(""));
  cv::Mat png;
  EXPECT_EQ(depth_to_bop_png(depth, 0.1, &png), 1);  // 7 m > 6.5535 m
  EXPECT_EQ(png.type(), CV_16UC1);
  EXPECT_EQ(png.at<uint16_t>(0), 0);
  EXPECT_EQ(png.at<uint16_t>(1), 12345);
  EXPECT_EQ(png.at<uint16_t>(2), 65000);
  EXPECT_EQ(png.at<uint16_t>(3), 0);
  EXPECT_EQ(png.at<uint16_t>(4), 0);
}

TEST(FrameSelector, SkipsFramesWhereTheRobotBarelyMoved) {
  FrameSelector selector(FrameSelectorOptions{});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(selector.moved_enough(pose));  // first frame
  selector.record_written(pose, Manoeuvre::kStraight);
  pose.translation().x() = 0.01;
  EXPECT_FALSE(selector.moved_enough(pose));
  pose.translation().x() = 0.03;
  EXPECT_TRUE(selector.moved_enough(pose));
  pose.translation().x() = 0.0;
  pose.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(selector.moved_enough(pose));
  selector.start_scene();
  EXPECT_TRUE(selector.moved_enough(Eigen::Isometry3d::Identity()));
}

TEST(FrameSelector, SplitsEightyTwentyWithinEachManoeuvreAndKeepsTheRatioWhenSkipping) {
  FrameSelector selector(FrameSelectorOptions{});
  EXPECT_EQ(selector.classify(0.5), Manoeuvre::kLeft);
  EXPECT_EQ(selector.classify(-0.5), Manoeuvre::kRight);
  EXPECT_EQ(selector.classify(0.05), Manoeuvre::kStraight);

  std::map<Split, int> counts;
  int skipped = 0;
  for (int i = 0; i < 300; ++i) {
    const Manoeuvre m = static_cast<Manoeuvre>(i % 3);
    const double visib = (i % 7 == 0) ? 0.15 : 0.9;  // below the train threshold, above the test one
    const auto split = selector.choose_split(m, visib);
    if (!split) {
      ++skipped;
      continue;
    }
    ++counts[*split];
    selector.record_written(Eigen::Isometry3d::Identity(), m);
  }
  EXPECT_GT(skipped, 0);
  const int total = counts[Split::kTrain] + counts[Split::kTest];
  EXPECT_EQ(total, 300 - skipped);
  EXPECT_NEAR(counts[Split::kTest], total / 5.0, 3.0);  // exact per manoeuvre, up to one image each
  EXPECT_FALSE(selector.choose_split(Manoeuvre::kLeft, 0.05).has_value());  // below both thresholds
}

TEST(FrameSelector, SplitBlocksKeepConsecutiveImagesTogether) {
  FrameSelectorOptions options;
  options.split_block = 10;
  FrameSelector selector(options);
  std::vector<Split> splits;
  for (int i = 0; i < 100; ++i) {
    splits.push_back(*selector.choose_split(Manoeuvre::kStraight, 1.0));
    selector.record_written(Eigen::Isometry3d::Identity(), Manoeuvre::kStraight);
  }
  for (int i = 0; i < 100; ++i) EXPECT_EQ(splits[i], (i / 10) % 5 == 4 ? Split::kTest : Split::kTrain) << i;
}

// ------------------------------------------------------------------------------------------------------------

class BopDatasetTest : public ::testing::Test {
 protected:
  BopDatasetTest() : dir_("dataset") {}
  void SetUp() override {
    options_.model_ply = write_box_ply(dir_.path);
    options_.output_dir = (dir_.path / "out").string();
  }
  TempDir dir_;
  BopDatasetOptions options_;
};

TEST_F(BopDatasetTest, WrittenDatasetReadsBackSelfConsistent) {
  BopDatasetWriter writer;
  ASSERT_TRUE(writer.open(options_).ok());

  // Two scenes; the box 1.2..1.6 m ahead, turning, partly outside the image in some frames, and occluded at the
  // bottom by a bar like a bumper.
  int written = 0;
  for (int scene = 0; scene < 2; ++scene) {
    for (int i = 0; i < 6; ++i) {
      const Eigen::Isometry3d T_W_C = camera_at(0.05 * i, 0.0, 0.02 * i);
      const Eigen::Isometry3d T_W_O = box_at(1.4 + 0.05 * i, (scene ? -0.25 : 0.1) + 0.02 * i, 0.1 * i);
      const BopFrame frame = render_frame_for_test(writer.mesh(), T_W_C, T_W_O, /*occluded_rows=*/28);
      Annotation annotation;
      ASSERT_TRUE(writer.annotate(frame, &annotation).ok());
      const Split split = (i % 3 == 2) ? Split::kTest : Split::kTrain;
      int im_id = -1;
      ASSERT_TRUE(writer.write(split, scene, frame, annotation, &im_id).ok());
      EXPECT_EQ(im_id, i);
      ++written;
    }
  }
  ASSERT_TRUE(writer.close().ok());
  EXPECT_EQ(writer.images_written(), written);
  EXPECT_EQ(writer.images_written(Split::kTest), 4);

  const fs::path root(options_.output_dir);
  const JsonValue camera = read_json(root / "camera.json");
  const pushflow::camera::PinholeCamera K = test_camera();
  EXPECT_EQ(camera["width"].number, K.width);
  EXPECT_EQ(camera["fx"].number, K.fx);
  EXPECT_EQ(camera["depth_scale"].number, 0.1);

  const JsonValue models_info = read_json(root / "models" / "models_info.json");
  EXPECT_NEAR(models_info["1"]["diameter"].number, std::sqrt(kBoxX * kBoxX + kBoxY * kBoxY + kBoxZ * kBoxZ), 1e-3);
  EXPECT_NEAR(models_info["1"]["size_x"].number, kBoxX, 1e-6);
  EXPECT_TRUE(fs::exists(root / "models" / "obj_000001.ply"));
  EXPECT_TRUE(fs::exists(root / "models" / "box_texture.png"));

  const int images_checked = bop_test::check_bop_dataset(root, writer.mesh(), /*bbox_tolerance_px=*/1.5,
                                                        [&](const bop_test::ImageEntry& e) {
    const JsonValue& info = *e.info;
    EXPECT_GT(info["visib_fract"].number, 0.2);
    EXPECT_LT(info["visib_fract"].number, 1.0);  // the bar occludes part of the box
    // Depth: value * depth_scale = mm, the box's depth inside the visible mask.
    cv::Point inside;
    cv::minMaxLoc(e.mask_visib, nullptr, nullptr, nullptr, &inside);
    EXPECT_NEAR(e.depth.at<uint16_t>(inside) * (*e.camera)["depth_scale"].number, e.t_m2c_mm.z(), 0.1);
    const cv::Mat rgb = cv::imread((e.scene_dir / "rgb" / (e.name + ".png")).string());
    EXPECT_EQ(rgb.at<cv::Vec3b>(inside), cv::Vec3b(50, 100, 200));  // stored BGR, given RGB
  });
  EXPECT_EQ(images_checked, written);

  const JsonValue targets = read_json(root / "test_targets_bop19.json");
  ASSERT_EQ(targets.kind, JsonValue::kArray);
  EXPECT_EQ(targets.items.size(), 4u);
  EXPECT_EQ(targets[0]["inst_count"].number, 1);

  // The project's own evaluation readers accept the files and see the same poses.
  std::vector<pushflow::pose_metrics::GtPose> poses;
  ASSERT_TRUE(pushflow::pose_metrics::read_scene_gt((root / "train" / "000000" / "scene_gt.json").string(), &poses).ok());
  EXPECT_EQ(poses.size(), 4u);
  std::map<int, double> diameters_mm;
  ASSERT_TRUE(
      pushflow::pose_metrics::read_models_info_diameters((root / "models" / "models_info.json").string(), &diameters_mm)
          .ok());
  EXPECT_NEAR(diameters_mm[1], std::sqrt(kBoxX * kBoxX + kBoxY * kBoxY + kBoxZ * kBoxZ), 1e-3);

  EXPECT_TRUE(bop_test::python_json_accepts(root)) << "python's json module rejects a file";
}

TEST_F(BopDatasetTest, RefusesAnExistingDatasetUnlessOverwriteIsSet) {
  {
    BopDatasetWriter first;
    ASSERT_TRUE(first.open(options_).ok());
    ASSERT_TRUE(first.close().ok());
  }
  BopDatasetWriter second;
  const pushflow::Status refused = second.open(options_);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("already holds a dataset"), std::string::npos) << refused.message();

  // A user's own file in the folder survives an overwrite; only the dataset's entries go.
  std::ofstream(fs::path(options_.output_dir) / "notes.txt") << "keep me";
  options_.overwrite = true;
  BopDatasetWriter third;
  ASSERT_TRUE(third.open(options_).ok());
  EXPECT_TRUE(fs::exists(fs::path(options_.output_dir) / "notes.txt"));
  EXPECT_FALSE(fs::exists(fs::path(options_.output_dir) / "test_targets_bop19.json"));
}

TEST_F(BopDatasetTest, BadOutputFolderAndModelGiveClearErrors) {
  const fs::path file = dir_.path / "a_file";
  std::ofstream(file) << "x";
  options_.output_dir = file.string();
  BopDatasetWriter writer;
  pushflow::Status status = writer.open(options_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("is not a folder"), std::string::npos) << status.message();

  options_.output_dir = (file / "below_a_file").string();
  status = BopDatasetWriter().open(options_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot create output_dir"), std::string::npos) << status.message();

  options_.output_dir = (dir_.path / "out2").string();
  options_.model_ply = (dir_.path / "no_such.ply").string();
  status = BopDatasetWriter().open(options_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no_such.ply"), std::string::npos) << status.message();

  fs::remove(dir_.path / "box_texture.png");
  options_.model_ply = (dir_.path / "box.ply").string();
  status = BopDatasetWriter().open(options_);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("box_texture.png"), std::string::npos) << status.message();
}

TEST_F(BopDatasetTest, RejectsFramesThatDoNotMatchTheCamera) {
  BopDatasetWriter writer;
  ASSERT_TRUE(writer.open(options_).ok());
  BopFrame frame = render_frame_for_test(writer.mesh(), camera_at(0, 0, 0), box_at(1.5, 0, 0), 0);
  Annotation annotation;
  ASSERT_TRUE(writer.annotate(frame, &annotation).ok());
  ASSERT_TRUE(writer.write(Split::kTrain, 0, frame, annotation).ok());

  BopFrame wrong_depth = frame;
  wrong_depth.depth_m = cv::Mat::zeros(10, 10, CV_32FC1);
  EXPECT_FALSE(writer.annotate(wrong_depth, &annotation).ok());

  BopFrame other_camera = frame;
  other_camera.K.fx *= 2;
  const pushflow::Status status = writer.annotate(other_camera, &annotation);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("intrinsics changed"), std::string::npos) << status.message();

  BopFrame bad_pose = frame;
  bad_pose.T_W_O.translation().x() = std::nan("");
  EXPECT_FALSE(writer.annotate(bad_pose, &annotation).ok());
}

// ------------------------------------------------------------------------------------------------------------
// The node, driven through the SDK's FakeProcessContext.

namespace {

// Sets the node's inputs to one synthetic frame with the robot at (x, 0, 0) and the box 1.4 m ahead of it.
void set_frame_inputs(pushflow::testing::FakeProcessContext& ctx, const pushflow::object_model::TriangleMesh& mesh, double x_m,
                      int64_t stamp_ns) {
  Eigen::Isometry3d T_W_R = Eigen::Isometry3d::Identity();
  T_W_R.translation().x() = x_m;
  const Eigen::Isometry3d T_R_C = camera_at(0, 0, 0);
  const BopFrame frame = render_frame_for_test(mesh, T_W_R * T_R_C, box_at(x_m + 1.4, 0.05, 0.2), 28);
  pushflow::msg::CameraInfo camera;
  camera.set_width(frame.K.width);
  camera.set_height(frame.K.height);
  camera.set_fx(frame.K.fx);
  camera.set_fy(frame.K.fy);
  camera.set_cx(frame.K.cx);
  camera.set_cy(frame.K.cy);
  *camera.mutable_t_r_c() = pushflow::pose_to_msg(T_R_C, stamp_ns, "R", "C");
  ctx.set_input("image", pushflow::ImageFrame{frame.rgb, camera}, stamp_ns);
  ctx.set_input("depth", pushflow::ImageFrame{frame.depth_m, camera}, stamp_ns);
  ctx.set_input("mask", pushflow::ImageFrame{frame.visible_mask, camera}, stamp_ns);
  ctx.set_input("robot_pose", pushflow::pose_to_msg(T_W_R, stamp_ns, "W", "R"), stamp_ns);
  ctx.set_input("object_pose_gt", pushflow::pose_to_msg(frame.T_W_O, stamp_ns, "W", "O"), stamp_ns);
  ctx.set_stamp_ns(stamp_ns);
}

}  // namespace

TEST_F(BopDatasetTest, NodeStartsASceneAtEachStartSkipsStillFramesAndStopsWhenFull) {
  pushflow::bop::BopWriterNode node;
  pushflow::testing::FakeProcessContext ctx(node);
  ctx.set_param("output_dir", options_.output_dir);
  ctx.set_param("model_ply", options_.model_ply);
  ctx.set_param("num_images", int64_t{6});
  ASSERT_TRUE(node.open(ctx).ok());
  pushflow::object_model::TriangleMesh mesh;
  ASSERT_TRUE(pushflow::object_model::read_ply_mesh(options_.model_ply, 0.001, &mesh).ok());

  pushflow::msg::EpisodeEvent start;
  start.set_kind(pushflow::msg::EpisodeEvent::START);
  ctx.set_input("episode", start, 0);
  int64_t t_ns = 0;
  auto fire = [&](double x_m) {
    t_ns += 66'666'667;
    set_frame_inputs(ctx, mesh, x_m, t_ns);
    const pushflow::Status status = node.process(ctx);
    EXPECT_TRUE(status.ok()) << status.message();
  };
  fire(0.0);
  fire(0.005);  // barely moved: skipped
  fire(0.05);
  fire(0.10);
  EXPECT_FALSE(ctx.stop_reason().has_value());
  ctx.set_input("episode", start, t_ns);  // the next trial
  fire(0.0);  // a new scene's first frame is always written
  fire(0.05);
  fire(0.10);  // the 6th image: the node asks the graph to stop
  ASSERT_TRUE(ctx.stop_reason().has_value());
  EXPECT_NE(ctx.stop_reason()->find("6 images"), std::string::npos) << *ctx.stop_reason();
  fire(0.15);  // already in flight when the stop was asked for: ignored
  ASSERT_TRUE(node.close(ctx).ok());

  const fs::path root(options_.output_dir);
  EXPECT_EQ(read_json(root / "train" / "000000" / "scene_gt.json").members.size(), 3u);
  EXPECT_EQ(read_json(root / "train" / "000001" / "scene_gt.json").members.size(), 2u);
  EXPECT_EQ(read_json(root / "test" / "000001" / "scene_gt.json").members.count("1"), 1u);  // image 4 of 6 overall
  EXPECT_EQ(ctx.metrics().at("images_written"), 6.0);
  EXPECT_EQ(ctx.metrics().at("frames_skipped_motion"), 1.0);
  EXPECT_EQ(bop_test::check_bop_dataset(root, mesh, 1.5), 6);
}
