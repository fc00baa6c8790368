// pushflow-calibrate: the camera mount T_R_C and the box marker's offset T_M_O from a robot's bag. See README.md.
//
// 1. The bag plays through the estimator's own perception (graph: rosbag_source -> camera_pose -> pose_to_bbox, the
//    RoI from the box's motion-capture pose through the mount as drawn -> zebrapose -> pnp -> region_tracker, which
//    refines each PnP pose on the frame's own contour; --refine none leaves PnP's), run by `pushflow run`, which
//    records each frame's T_C_O into a bag of estimates.
// 2. Each estimate meets the motion-capture poses of the robot and the box's markers at its stamp (interpolated).
// 3. mount_calibration.h fits T_R_C and T_M_O to all frames; the result, its residuals before and after, and each
//    frame's errors are written out.

#include "mount_calibration.h"

#include <object_model/triangle_mesh.h>
#include <pushflow/assets.h>
#include <pushflow/pose_conversions.h>
#include <ros_messages/ros_messages.h>
#include <graph_run.h>
#include <pose_text.h>
#include <recording_flags.h>
#include <ros_messages/bag_reader.h>
#include <tool_cli.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>

namespace pushflow::calibrate {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTool = "pushflow-calibrate";
constexpr int kBadBag = 2;       // the bag cannot be read, lacks a topic, or holds a bad message
constexpr int kFailed = 3;       // the perception run failed, or too few frames had a pose
constexpr int64_t kOneDayNs = int64_t{86'400} * 1'000'000'000;
constexpr double kMaxPoseGapS = 0.1;  // motion capture must have poses this close around a frame

struct Stamped {
  int64_t t_ns;
  Eigen::Isometry3d T;
};

std::string joined(const std::vector<double>& v, const char* separator = ",") {
  std::ostringstream s;
  s << std::setprecision(9);
  for (size_t i = 0; i < v.size(); ++i) s << (i ? separator : "") << v[i];
  return s.str();
}

// The pose at t_ns between the samples around it (position linear, rotation slerp); false when no sample lies
// within kMaxPoseGapS on both sides.
bool interpolate(const std::vector<Stamped>& poses, int64_t t_ns, Eigen::Isometry3d* T) {
  const auto hi = std::lower_bound(poses.begin(), poses.end(), t_ns,
                                   [](const Stamped& p, int64_t t) { return p.t_ns < t; });
  if (hi == poses.end()) return false;
  if (hi->t_ns == t_ns) {
    *T = hi->T;
    return true;
  }
  if (hi == poses.begin()) return false;
  const Stamped& a = *(hi - 1);
  const Stamped& b = *hi;
  if (static_cast<double>(b.t_ns - a.t_ns) * 1e-9 > 2 * kMaxPoseGapS) return false;
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  *T = Eigen::Isometry3d::Identity();
  T->linear() = Eigen::Quaterniond(a.T.linear()).slerp(f, Eigen::Quaterniond(b.T.linear())).toRotationMatrix();
  T->translation() = (1 - f) * a.T.translation() + f * b.T.translation();
  return true;
}

// Every pose of a topic with its stamp, in stamp order.
Status stamped_poses(ros_messages::BagReader& bag, const std::string& topic, std::vector<Stamped>* out) {
  std::vector<msg::Pose> poses;
  PF_RETURN_IF_ERROR(bag.poses(topic, &poses));
  for (const msg::Pose& pose : poses) {
    Eigen::Isometry3d T;
    PF_RETURN_IF_ERROR(pose_from_msg(pose, bag.describe() + ", topic '" + topic + "'", &T));
    out->push_back({pose.header().stamp_ns(), T});
  }
  // In place: a temporary buffer (std::stable_sort's) is not aligned for Eigen's types.
  std::sort(out->begin(), out->end(), [](const Stamped& a, const Stamped& b) { return a.t_ns < b.t_ns; });
  return Status::Ok();
}

// The graph time rosbag_source gives the bag's first stamp (its time_origin "auto"), over the topics it plays.
int64_t graph_origin_ns(ros_messages::BagReader& bag, const std::vector<std::string>& topics) {
  rosbag::View view(bag.bag(), rosbag::TopicQuery(topics));
  const int64_t begin_ns = ros_messages::from_ros_time(view.getBeginTime());
  return begin_ns >= kOneDayNs ? begin_ns : 0;
}

struct Options {
  tool_cli::RecordingFlags r;
  std::string json, model = "obj_000001.ply", pushflow, work, estimates, refine = "tracker";
  double metres_per_unit = 0.001, floor_z_m = 0;
};

// The perception graph over the bag: each frame's T_C_O (pnp, or the region tracker started from it) recorded into
// estimates_bag.
std::string perception_graph(const Options& o, const Eigen::Isometry3d& T_R_C, const std::string& estimates_bag) {
  std::ostringstream g;
  g << "# Written by pushflow-calibrate: the estimator's perception over a bag, its poses recorded.\n"
    << "executor { clock: SIM threads: 2 seed: 1 }\n"
    << "node {\n  name: \"bag\" plugin: \"rosbag_source\"\n"
    << "  param { key: \"bag_path\" value: \"" << fs::absolute(o.r.bag).string() << "\" }\n"
    << "  param { key: \"image_topic\" value: \"" << o.r.image_topic << "\" }\n"
    << "  param { key: \"camera_info_topic\" value: \"" << o.r.camera_info_topic << "\" }\n"
    << "  param { key: \"robot_pose_topic\" value: \"" << o.r.robot_pose_topic << "\" }\n"
    << "  param { key: \"object_pose_topic\" value: \"" << o.r.object_pose_topic << "\" }\n"
    << "  param { key: \"T_R_C\" value: \"" << joined(tool_cli::pose_values(T_R_C)) << "\" }\n}\n"
    << "node {\n  name: \"camera\" plugin: \"camera_pose\"\n"
    << "  input { port: \"image\" from: \"bag.image\" }\n  input { port: \"robot_pose\" from: \"bag.robot_pose\" }\n}\n"
    << "node {\n  name: \"roi\" plugin: \"pose_to_bbox\"\n"
    << "  input { port: \"prediction\" from: \"bag.object_pose\" }\n  input { port: \"image\" from: \"camera.image\" }\n}\n"
    << "node { name: \"codes\" plugin: \"zebrapose\" input { port: \"roi\" from: \"roi.roi\" } }\n"
    << "node {\n  name: \"pnp\" plugin: \"pnp\"\n  param { key: \"threshold_px\" value: \"8\" }\n"
    << "  input { port: \"correspondences\" from: \"codes.correspondences\" }\n"
    << "  input { port: \"initial_guess\" from: \"roi.prediction_camera\" }\n}\n";
  // The tracker fires on the frames PnP answered (its reseed wired EXACT), starts from PnP's pose and aligns the box's
  // contour with the frame's colours; every such frame gives a pose (min_confidence 0): the fit's robust weights
  // judge them, as they judge PnP's.
  const bool tracker = o.refine == "tracker";
  if (tracker)
    g << "node {\n  name: \"tracker\" plugin: \"region_tracker\"\n  param { key: \"min_confidence\" value: \"0\" }\n"
      << "  input { port: \"image\" from: \"camera.image\" }\n"
      << "  input { port: \"reseed\" from: \"pnp.object_pose_camera\" policy: EXACT }\n}\n";
  g << "node {\n  name: \"record\" plugin: \"rosbag_recorder\"\n"
    << "  param { key: \"bag_path\" value: \"" << estimates_bag << "\" }\n"
    << "  param { key: \"overwrite\" value: \"true\" }\n"
    << "  input { port: \"estimate\" from: \"" << (tracker ? "tracker" : "pnp") << ".object_pose_camera\" }\n}\n";
  return g.str();
}

struct Stats {
  double median = 0, p90 = 0, max = 0;
};

Stats stats_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return {};
  return {v[v.size() / 2], v[std::min(v.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(v.size())))],
          v.back()};
}

std::string stats_json(const std::vector<FrameResidual>& r) {
  std::vector<double> t, a;
  for (const FrameResidual& f : r) {
    t.push_back(1e3 * f.translation_m);
    a.push_back(f.rotation_rad * 180 / M_PI);
  }
  const Stats st = stats_of(t), sa = stats_of(a);
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "{\"translation_mm\": {\"median\": " << st.median << ", \"p90\": " << st.p90
    << ", \"max\": " << st.max << "}, \"rotation_deg\": {\"median\": " << sa.median << ", \"p90\": " << sa.p90
    << ", \"max\": " << sa.max << "}}";
  return s.str();
}

int fail(const Status& s, int code) {
  std::fprintf(stderr, "%s: %s\n", kTool, s.message().c_str());
  return code;
}

int run(int argc, char** argv) {
  CLI::App app;
  tool_cli::configure(
      &app,
      std::string("usage: ") + kTool +
          " --bag B --image-topic T --camera-info-topic T --robot-pose-topic T --object-pose-topic T\n"
          "       [--T-R-C x,y,z,qw,qx,qy,qz] --json OUT.json [options]\n\n"
          "Estimates the camera mount T_R_C (the camera in the frame of the robot pose topic) and the box marker's\n"
          "offset T_M_O (the box model frame in the frame its motion-capture pose names) jointly, from a bag of\n"
          "camera images and the motion-capture poses of the robot and the box: the bag plays through the\n"
          "estimator's own perception (CNN and PnP, refined by the region tracker), and a robust least-squares\n"
          "fit makes each frame's box pose through the camera, T_W_R T_R_C T_C_O, meet its pose from the markers,\n"
          "T_W_M T_M_O. The robot and the box should move in front of each other: turns, distances and the box's\n"
          "yaw seen from several sides.",
      "exit status: 0 done, 1 bad command line, 2 a bag that cannot be read, lacks a topic or holds a bad message\n"
      "(named), 3 the perception run failed or gave too few frames with a pose");
  Options o;
  tool_cli::add_recording_flags(
      &app, &o.r, "the mount as drawn, the fit's start: x,y,z (m),qw,qx,qy,qz (default: the bag's TF, --tf-topic)");
  app.add_option("--json", o.json, "the result: T_R_C, T_M_O and the residuals; OUT.frames.csv beside it has each "
                 "frame's errors")->option_text("OUT.json")->required();
  app.add_option("--model", o.model, "the box's PLY model (a path or a shared asset; default obj_000001.ply): the "
                 "height of its frame above its bottom face")->option_text("PLY");
  app.add_option("--metres-per-unit", o.metres_per_unit, "PLY units to metres (default 0.001)")
      ->option_text("X")->transform(tool_cli::Number(0, 1e3, true));
  app.add_option("--floor-z", o.floor_z_m, "the floor's height in the motion-capture frame, m (default 0)")
      ->option_text("M")->transform(tool_cli::Number(-100, 100));
  app.add_option("--pushflow", o.pushflow, "the pushflow CLI that runs the perception (default: beside this tool)")
      ->option_text("PATH");
  app.add_option("--work", o.work, "folder for the perception graph and its bag of estimates (default: a "
                 "temporary folder, removed at the end)")->option_text("DIR");
  app.add_option("--refine", o.refine, "tracker (default): the region tracker refines each PnP pose on the frame's "
                 "contour; none: PnP's poses as they are")
      ->option_text("tracker|none")->check(CLI::IsMember({"tracker", "none"}));
  app.add_option("--estimates", o.estimates, "fit the camera's poses of an earlier run (the estimates.bag its --work "
                 "folder kept) instead of running the perception again")->option_text("BAG");
  if (const int rc = tool_cli::parse(&app, kTool, argc, argv); rc >= 0) return rc;

  Eigen::Isometry3d T_R_C_guess = Eigen::Isometry3d::Identity();
  if (std::string error; !o.r.T_R_C_text.empty() && !tool_cli::parse_pose_text(o.r.T_R_C_text, &T_R_C_guess, &error)) {
    std::fprintf(stderr, "%s: --T-R-C %s\nsee %s --help\n", kTool, error.c_str(), kTool);
    return tool_cli::kUsageError;
  }
  object_model::TriangleMesh mesh;
  if (Status s = object_model::read_object_model(o.model, o.metres_per_unit, "--model", &mesh); !s.ok()) {
    std::fprintf(stderr, "%s: %s\n", kTool, s.message().c_str());
    return tool_cli::kUsageError;
  }
  const fs::path json_folder = fs::absolute(o.json).parent_path();
  if (std::error_code ec; fs::is_directory(o.json, ec) || !fs::is_directory(json_folder, ec) ||
                          access(json_folder.c_str(), W_OK) != 0) {
    std::fprintf(stderr, "%s: --json '%s' cannot be written (a folder, or in no writable folder)\n", kTool,
                 o.json.c_str());
    return tool_cli::kUsageError;
  }

  ros_messages::BagReader bag(o.r.bag);
  std::vector<Stamped> robot, markers;
  // One step at a time: each needs the one before it to have worked.
  const std::function<Status()> steps[] = {[&] { return tool_cli::open_recording(bag, o.r, &T_R_C_guess); },
                                           [&] { return stamped_poses(bag, o.r.robot_pose_topic, &robot); },
                                           [&] { return stamped_poses(bag, o.r.object_pose_topic, &markers); }};
  for (const auto& step : steps)
    if (Status s = step(); !s.ok()) return fail(s, kBadBag);
  const int64_t origin_ns =
      graph_origin_ns(bag, {o.r.image_topic, o.r.camera_info_topic, o.r.robot_pose_topic, o.r.object_pose_topic});

  // 1. Perception over the bag (or an earlier run's estimates).
  std::string estimates = o.estimates;
  std::error_code ec;
  const bool temporary = o.work.empty();
  const fs::path work = temporary ? fs::temp_directory_path() / ("pushflow-calibrate-" + std::to_string(getpid()))
                                  : fs::path(o.work);
  if (estimates.empty()) {
    fs::create_directories(work, ec);
    if (ec) return fail(Status::Error("cannot make the folder '" + work.string() + "': " + ec.message()), kFailed);
    const std::string graph = (work / "perception.pbtxt").string();
    estimates = (work / "estimates.bag").string();
    std::ofstream(graph) << perception_graph(o, T_R_C_guess, estimates);
    std::fprintf(stderr, "%s: %zu robot poses, %zu box poses; running the perception over the images (%s)...\n",
                 bag.describe().c_str(), robot.size(), markers.size(), graph.c_str());
    if (std::string error; !graph_run::run(graph_run::pushflow_binary(o.pushflow), graph,
                                           (work / "perception.log").string(), "the perception run", &error))
      return fail(Status::Error(error), kFailed);
  }
  ros_messages::BagReader estimates_bag(estimates);
  std::vector<Stamped> T_C_O;
  if (Status s = estimates_bag.open(); !s.ok()) return fail(s, kFailed);
  if (Status s = stamped_poses(estimates_bag, "/estimate/object_pose", &T_C_O); !s.ok()) return fail(s, kFailed);
  if (temporary && o.estimates.empty()) fs::remove_all(work, ec);

  // 2. The frames: each estimate with the motion-capture poses at its stamp.
  std::vector<CalibrationFrame> frames;
  std::vector<int64_t> stamps;
  for (const Stamped& e : T_C_O) {
    CalibrationFrame f;
    f.T_C_O = e.T;
    const int64_t t = e.t_ns + origin_ns;
    if (interpolate(robot, t, &f.T_W_R) && interpolate(markers, t, &f.T_W_M)) {
      frames.push_back(f);
      stamps.push_back(t);
    }
  }
  std::fprintf(stderr, "%s: %zu frames with a pose, %zu of them with motion capture around them\n", kTool,
               T_C_O.size(), frames.size());

  // 3. The fit.
  CalibrationOptions options;
  options.object_height_m = o.floor_z_m - mesh.min_corner_m().z();
  CalibrationResult r;
  if (Status s = calibrate_mount(frames, T_R_C_guess, Eigen::Isometry3d::Identity(), options, &r); !s.ok())
    return fail(s, kFailed);

  std::ofstream json(o.json, std::ios::trunc);
  json << "{\n  \"T_R_C\": [" << joined(tool_cli::pose_values(r.T_R_C), ", ") << "],\n  \"T_M_O\": ["
       << joined(tool_cli::pose_values(r.T_M_O), ", ") << "],\n  \"T_R_C_start\": [" << joined(tool_cli::pose_values(T_R_C_guess), ", ")
       << "],\n  \"residuals\": {\"frames\": " << frames.size() << ", \"iterations\": " << r.iterations
       << ", \"conditioning\": " << r.conditioning << ",\n    \"before\": " << stats_json(r.before)
       << ",\n    \"after\": " << stats_json(r.after) << "}\n}\n";
  const std::string frames_csv = fs::path(o.json).replace_extension(".frames.csv").string();
  std::ofstream csv(frames_csv);
  csv << "stamp_ns,translation_mm_before,rotation_deg_before,translation_mm_after,rotation_deg_after,weight\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    csv << stamps[i] << ',' << 1e3 * r.before[i].translation_m << ',' << r.before[i].rotation_rad * 180 / M_PI << ','
        << 1e3 * r.after[i].translation_m << ',' << r.after[i].rotation_rad * 180 / M_PI << ',' << r.after[i].weight
        << '\n';
  }
  json.close();
  csv.close();
  if (!json || !csv) return fail(Status::Error("writing '" + o.json + "' or '" + frames_csv + "' failed"), kFailed);

  std::printf("calibrated on %zu frames (%d iterations, conditioning %.2g)\n", frames.size(), r.iterations,
              r.conditioning);
  std::printf("  T_R_C = %s\n  T_M_O = %s\n", joined(tool_cli::pose_values(r.T_R_C)).c_str(), joined(tool_cli::pose_values(r.T_M_O)).c_str());
  std::printf("  residuals before: %s\n  residuals after:  %s\n", stats_json(r.before).c_str(),
              stats_json(r.after).c_str());
  const std::vector<double> mount = tool_cli::pose_values(r.T_R_C);
  std::printf("  as graph parameters: rosbag_source T_R_C: \"%s\"; ros_image_source camera_position_m: \"%s\", "
              "camera_rotation_wxyz: \"%s\"\n",
              joined(mount).c_str(), joined({mount.begin(), mount.begin() + 3}).c_str(),
              joined({mount.begin() + 3, mount.end()}).c_str());
  std::printf("wrote %s and %s\n", o.json.c_str(), frames_csv.c_str());
  return 0;
}

}  // namespace
}  // namespace pushflow::calibrate

int main(int argc, char** argv) { return pushflow::calibrate::run(argc, argv); }
