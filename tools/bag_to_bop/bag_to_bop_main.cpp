// pushflow-bag-to-bop: a BOP dataset from a robot's bag of camera images and motion-capture poses. See README.md.
//
// The bag plays through a graph this tool writes and `pushflow run` runs:
//
//   rosbag_source --image, robot_pose, object_pose (T_W_M T_M_O)--> render_gt (depth, visible mask from the models)
//         |                                                              |
//         +--image, poses, yaw rate (pose_velocity, or an odometry topic)--+--> bop_writer --> OUT/ (BOP)
//
// bop_writer selects the frames (robot motion), splits them 80/20 within manoeuvres, rasterizes the full masks and
// writes scene_gt, scene_camera and scene_gt_info as it does for the simulated world.

#include <graph_run.h>
#include <pose_text.h>
#include <recording_flags.h>
#include <ros_messages/bag_reader.h>
#include <tool_cli.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace pushflow::bag_to_bop {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTool = "pushflow-bag-to-bop";
constexpr int kBadBag = 2;  // the bag cannot be read, lacks a topic or holds the wrong type
constexpr int kFailed = 3;  // the output cannot be written, or the conversion run failed

struct Options {
  tool_cli::RecordingFlags r;
  std::string out, odometry_topic, T_M_O_text, assets_dir, occluder_mask, pushflow, work;
  int64_t num_images = 10'000'000, test_every = 5, split_block = 1;
  double min_motion_m = 0.02, min_rotation_rad = 0.035, robot_length_m = 0.99, robot_width_m = 0.67;
  double max_pose_age_s = 0.1;
  bool overwrite = false;
};

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

std::string number(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

std::string param(const std::string& key, const std::string& value) {
  return "  param { key: " + quoted(key) + " value: " + quoted(value) + " }\n";
}

std::string input(const std::string& port, const std::string& from) {
  return "  input { port: " + quoted(port) + " from: " + quoted(from) + " }\n";
}

std::string conversion_graph(const Options& o) {
  const std::string assets = o.assets_dir.empty() ? "" : fs::absolute(o.assets_dir).string();
  std::ostringstream g;
  g << "# Written by pushflow-bag-to-bop: a bag's frames and motion-capture poses into a BOP dataset.\n"
    << "executor { clock: SIM threads: 2 seed: 1 }\n"
    << "node {\n  name: \"bag\" plugin: \"rosbag_source\"\n" << param("bag_path", fs::absolute(o.r.bag).string())
    << param("image_topic", o.r.image_topic) << param("camera_info_topic", o.r.camera_info_topic)
    << param("robot_pose_topic", o.r.robot_pose_topic) << param("object_pose_topic", o.r.object_pose_topic)
    << param("tf_topic", o.r.tf_topic);
  if (!o.r.T_R_C_text.empty()) g << param("T_R_C", o.r.T_R_C_text);
  if (!o.T_M_O_text.empty()) g << param("T_M_O", o.T_M_O_text);
  if (!o.odometry_topic.empty()) g << param("odometry_topic", o.odometry_topic);
  g << "}\n";
  const std::string yaw_rate = o.odometry_topic.empty() ? "motion.robot_state" : "bag.odometry";
  if (o.odometry_topic.empty())
    g << "node {\n  name: \"motion\" plugin: \"pose_velocity\"\n" << input("robot_pose", "bag.robot_pose") << "}\n";
  g << "node {\n  name: \"render\" plugin: \"render_gt\"\n" << param("assets_dir", assets)
    << param("robot_length_m", number(o.robot_length_m)) << param("robot_width_m", number(o.robot_width_m))
    << param("occluder_mask", o.occluder_mask.empty() ? "" : fs::absolute(o.occluder_mask).string())
    << param("max_pose_age_s", number(o.max_pose_age_s)) << input("image", "bag.image")
    << input("robot_pose", "bag.robot_pose") << input("object_pose", "bag.object_pose") << "}\n";
  g << "node {\n  name: \"bop\" plugin: \"bop_writer\"\n" << param("output_dir", fs::absolute(o.out).string())
    << param("num_images", std::to_string(o.num_images)) << param("overwrite", o.overwrite ? "true" : "false")
    << param("model_ply", assets.empty() ? "obj_000001.ply" : (fs::path(assets) / "obj_000001.ply").string())
    << param("min_motion_m", number(o.min_motion_m)) << param("min_rotation_rad", number(o.min_rotation_rad))
    << param("test_every", std::to_string(o.test_every)) << param("split_block", std::to_string(o.split_block))
    << input("image", "bag.image") << input("depth", "render.depth") << input("mask", "render.mask")
    << input("object_pose_gt", "bag.object_pose") << input("robot_pose", "bag.robot_pose")
    << input("robot_state", yaw_rate) << "}\n";
  return g.str();
}

// Images written per split, counted in the dataset.
int64_t images_in(const fs::path& split) {
  int64_t n = 0;
  std::error_code ec;
  for (const auto& scene : fs::directory_iterator(split, ec))
    for (const auto& f : fs::directory_iterator(scene.path() / "rgb", ec)) n += f.path().extension() == ".png";
  return n;
}

int fail(const std::string& message, int code) {
  std::fprintf(stderr, "%s: %s\n", kTool, message.c_str());
  return code;
}

int run(int argc, char** argv) {
  CLI::App app;
  tool_cli::configure(
      &app,
      std::string("usage: ") + kTool +
          " --bag B --out DIR --image-topic T --camera-info-topic T --robot-pose-topic T --object-pose-topic T\n"
          "       [--T-R-C x,y,z,qw,qx,qy,qz] [--T-M-O x,y,z,qw,qx,qy,qz] [options]\n\n"
          "Turns a robot's bag of camera images and the motion-capture poses of the robot and the box into a BOP\n"
          "dataset (train and test splits, models/), as the thesis built its recorded set. Each frame's box pose in\n"
          "the camera is T_C_O = (T_W_R T_R_C)^-1 T_W_M T_M_O, the poses interpolated at the frame's stamp. Depth\n"
          "and the visible mask are rendered from the box model at that pose, with the robot's bumper (a model of\n"
          "the robot's body, and optionally a fixed occluder image) hiding what it hides; the full mask, scene_gt,\n"
          "scene_camera and scene_gt_info follow the BOP toolkit's definitions. Frames where the robot barely\n"
          "moved are skipped, and the rest are split 80/20 within left turns, straight pushes and right turns.\n"
          "pushflow-code-labels and the trainers read the result as they read a simulated dataset.",
      "exit status: 0 done, 1 bad command line, 2 a bag that cannot be read or lacks a topic (named), 3 the\n"
      "output cannot be written or the conversion failed");
  Options o;
  tool_cli::add_recording_flags(&app, &o.r, "the camera mount (pushflow-calibrate's): x,y,z (m),qw,qx,qy,qz "
                                "(default: the bag's TF, --tf-topic)");
  app.add_option("--out", o.out, "the dataset folder (made if missing; its parent must exist)")
      ->option_text("DIR")->required();
  app.add_option("--T-M-O", o.T_M_O_text, "the box model frame in its markers' frame (pushflow-calibrate's; default "
                 "identity)")->option_text("POSE");
  app.add_option("--odometry-topic", o.odometry_topic, "nav_msgs/Odometry whose yaw rate sorts frames into turns "
                 "and straight pushes (default: the robot poses' own, over 0.05 s)")->option_text("T");
  app.add_option("--assets-dir", o.assets_dir, "folder with the box model obj_000001.ply (millimetres) and its "
                 "box_texture.png (default: the shared assets)")->option_text("DIR");
  app.add_option("--robot-length-m", o.robot_length_m, "the robot's body along x_R, bumper included (default 0.99)")
      ->option_text("M")->transform(tool_cli::Number(0.21, 10));
  app.add_option("--robot-width-m", o.robot_width_m, "the robot's body along y_R, the bumper's width (default 0.67)")
      ->option_text("M")->transform(tool_cli::Number(0.31, 10));
  app.add_option("--occluder-mask", o.occluder_mask, "PNG of the image size whose nonzero pixels hide the box too "
                 "(parts of the robot its model lacks)")->option_text("PNG");
  app.add_option("--num-images", o.num_images, "images to write at most (default: every selected frame)")
      ->option_text("N")->transform(tool_cli::Integer<int64_t>(1, 10'000'000));
  app.add_option("--min-motion-m", o.min_motion_m, "skip a frame unless the robot moved this far since the last "
                 "written one (default 0.02)")->option_text("M")->transform(tool_cli::Number(0, 10));
  app.add_option("--min-rotation-rad", o.min_rotation_rad, "... or turned this far (default 0.035)")
      ->option_text("RAD")->transform(tool_cli::Number(0, 3.2));
  app.add_option("--test-every", o.test_every, "every n-th image of a manoeuvre goes to test (default 5: 80/20)")
      ->option_text("N")->transform(tool_cli::Integer<int64_t>(2, 1000));
  app.add_option("--split-block", o.split_block, "consecutive images of a manoeuvre that share a split (default 1)")
      ->option_text("N")->transform(tool_cli::Integer<int64_t>(1, 100000));
  app.add_option("--max-pose-age-s", o.max_pose_age_s, "a frame without robot and box poses this close before it "
                 "is skipped (default 0.1)")->option_text("S")->transform(tool_cli::Number(0, 10));
  app.add_flag("--overwrite", o.overwrite, "replace a dataset already in --out (its BOP files and folders only)");
  app.add_option("--pushflow", o.pushflow, "the pushflow CLI that runs the conversion (default: beside this tool)")
      ->option_text("PATH");
  app.add_option("--work", o.work, "keep the conversion graph and its log in this folder (default: a temporary "
                 "folder, removed at the end)")->option_text("DIR");
  if (const int rc = tool_cli::parse(&app, kTool, argc, argv); rc >= 0) return rc;

  for (const auto& [flag, text] : {std::pair{"--T-R-C", &o.r.T_R_C_text}, std::pair{"--T-M-O", &o.T_M_O_text}}) {
    Eigen::Isometry3d T;
    if (std::string error; !text->empty() && !tool_cli::parse_pose_text(*text, &T, &error)) {
      std::fprintf(stderr, "%s: %s %s\nsee %s --help\n", kTool, flag, error.c_str(), kTool);
      return tool_cli::kUsageError;
    }
  }
  std::error_code ec;
  if (!o.occluder_mask.empty() && !fs::is_regular_file(o.occluder_mask, ec))
    return fail("--occluder-mask '" + o.occluder_mask + "' is not a file", tool_cli::kUsageError);
  if (!o.assets_dir.empty() && !fs::is_regular_file(fs::path(o.assets_dir) / "obj_000001.ply", ec))
    return fail("--assets-dir '" + o.assets_dir + "' holds no obj_000001.ply", tool_cli::kUsageError);
  const fs::path out = fs::absolute(o.out);
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    return fail("--out '" + o.out + "' is a file, not a folder", kFailed);
  if (!fs::is_directory(out.parent_path(), ec) || access(out.parent_path().c_str(), W_OK) != 0)
    return fail("--out '" + o.out + "': its parent folder '" + out.parent_path().string() +
                    "' does not exist or cannot be written",
                kFailed);
  if (!o.overwrite && fs::exists(out / "camera.json", ec))
    return fail("--out '" + o.out + "' already holds a dataset; --overwrite replaces it", kFailed);

  ros_messages::BagReader bag(o.r.bag);
  Eigen::Isometry3d T_R_C;
  Status checked = tool_cli::open_recording(bag, o.r, &T_R_C);
  if (checked.ok() && !o.odometry_topic.empty())
    checked = bag.check(o.odometry_topic, "--odometry-topic", {"nav_msgs/Odometry"});
  if (!checked.ok()) return fail(checked.message(), kBadBag);

  const bool temporary = o.work.empty();
  const fs::path work = temporary ? fs::temp_directory_path() / ("pushflow-bag-to-bop-" + std::to_string(getpid()))
                                  : fs::path(o.work);
  fs::create_directories(work, ec);
  if (ec) return fail("cannot make the folder '" + work.string() + "': " + ec.message(), kFailed);
  const std::string graph = (work / "bag_to_bop.pbtxt").string();
  std::ofstream(graph) << conversion_graph(o);
  std::fprintf(stderr, "%s: rendering the frames' masks and depth and writing the dataset (%s)...\n",
               bag.describe().c_str(), graph.c_str());
  std::string error;
  const bool converted = graph_run::run(graph_run::pushflow_binary(o.pushflow), graph,
                                        (work / "bag_to_bop.log").string(), "the conversion", &error);
  if (temporary) fs::remove_all(work, ec);
  if (!converted) return fail(error, kFailed);

  const int64_t train = images_in(out / "train"), test = images_in(out / "test");
  if (train + test == 0)
    return fail(bag.describe() + ": no frame had the box in view with motion capture around it", kFailed);
  std::printf("wrote %lld images (train %lld, test %lld) to %s\n", static_cast<long long>(train + test),
              static_cast<long long>(train), static_cast<long long>(test), out.string().c_str());
  return 0;
}

}  // namespace
}  // namespace pushflow::bag_to_bop

int main(int argc, char** argv) { return pushflow::bag_to_bop::run(argc, argv); }
