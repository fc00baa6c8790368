// The shipped graph files: every one validates against the built plugins without a warning, and the documented
// one-node swaps of the vision loop (graphs/push_vision.pbtxt, overlays of it) are exactly that.

#include <pushflow/runtime/graph_file.h>
#include <pushflow/runtime/plugin_loader.h>
#include <pushflow/runtime/validator.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>

namespace pushflow::runtime {
namespace {

namespace fs = std::filesystem;
const std::string kGraphs = std::string(PUSHFLOW_SOURCE_DIR) + "/graphs/";

GraphFile load(const std::string& name) {
  GraphFile file;
  const Status status = load_graph_file(kGraphs + name, &file);
  EXPECT_TRUE(status.ok()) << status.message();
  return file;
}

std::map<std::string, graph::Node> nodes_by_name(const GraphFile& file) {
  std::map<std::string, graph::Node> nodes;
  for (const auto& node : file.graph.node()) nodes[node.name()] = node;
  return nodes;
}

// The names of the nodes that differ between two graphs (present in one only, or not equal).
std::set<std::string> differing_nodes(const GraphFile& a, const GraphFile& b) {
  std::set<std::string> names;
  const auto na = nodes_by_name(a), nb = nodes_by_name(b);
  for (const auto& [name, node] : na) {
    auto it = nb.find(name);
    if (it == nb.end() || !google::protobuf::util::MessageDifferencer::Equals(node, it->second)) names.insert(name);
  }
  for (const auto& [name, node] : nb) {
    if (!na.count(name)) names.insert(name);
  }
  return names;
}

// The ROS plugins (rosbag_*, ros_*) are built only where ROS 1 is found (cmake/pushflow_ros.cmake).
bool is_ros_plugin(const std::string& plugin) { return plugin.rfind("ros_", 0) == 0 || plugin.rfind("rosbag_", 0) == 0; }

// The first ROS plugin a graph names, or empty.
std::string ros_plugin_of(const GraphFile& file) {
  for (const auto& node : file.graph.node())
    if (is_ros_plugin(node.plugin())) return node.plugin();
  return "";
}

TEST(Graphs, EveryShippedGraphValidates) {
  PluginLoader loader({PUSHFLOW_BUILD_PLUGIN_DIR});
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kGraphs)) {
    if (entry.path().extension() != ".pbtxt") continue;
    GraphFile file;
    Status status = load_graph_file(entry.path().string(), &file);
    if (status.ok() && !PUSHFLOW_HAVE_ROS && !ros_plugin_of(file).empty()) {
      std::cout << entry.path().filename() << ": not validated, it needs the ROS plugin " << ros_plugin_of(file)
                << " and this build has no ROS\n";
      continue;
    }
    ResolvedGraph resolved;
    if (status.ok()) status = validate_graph(file, loader, &resolved);
    EXPECT_TRUE(status.ok()) << entry.path().filename() << ": " << status.message();
    for (const std::string& warning : resolved.warnings) ADD_FAILURE() << entry.path().filename() << ": " << warning;
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(Graphs, TheVisionLoopRunsTheCnnAndTheAblationSwapsOnlyTheCodesNode) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile ablation = load("push_vision_ablation_gt_codes.pbtxt");
  EXPECT_EQ(nodes_by_name(vision).at("codes").plugin(), "zebrapose");
  EXPECT_EQ(nodes_by_name(ablation).at("codes").plugin(), "render_codes");
  EXPECT_EQ(differing_nodes(vision, ablation), std::set<std::string>{"codes"});
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(vision.graph.executor(), ablation.graph.executor()));
}

TEST(Graphs, TheDetectorBaselineSwapsTheRoiNodeAndDropsOnlyThePredictedInitialGuess) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile detector = load("push_vision_cnn_detector.pbtxt");
  EXPECT_EQ(nodes_by_name(detector).at("roi").plugin(), "cnn_detector");
  EXPECT_EQ(differing_nodes(vision, detector), (std::set<std::string>{"pnp", "roi"}));
  graph::Node pnp = nodes_by_name(vision).at("pnp");
  auto* inputs = pnp.mutable_input();
  for (int i = 0; i < inputs->size(); ++i) {
    if (inputs->Get(i).port() == "initial_guess") {
      inputs->DeleteSubrange(i, 1);
      break;
    }
  }
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(pnp, nodes_by_name(detector).at("pnp")));
}

TEST(Graphs, TheWaitUntilVariantIsPushVisionWithOnePolicyChanged) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile wait_until = load("push_vision_wait_until.pbtxt");
  EXPECT_EQ(differing_nodes(vision, wait_until), std::set<std::string>{"roi"});
  const graph::Node roi = nodes_by_name(wait_until).at("roi");
  ASSERT_EQ(roi.input(0).port(), "prediction");
  EXPECT_EQ(roi.input(0).policy(), graph::WAIT_UNTIL);
}

TEST(Graphs, TheOtherVisionLoopsRunTheCnnToo) {
  for (const char* name : {"push_vision_cold_start.pbtxt", "push_vision_wait_until.pbtxt"}) {
    EXPECT_EQ(nodes_by_name(load(name)).at("codes").plugin(), "zebrapose") << name;
  }
}

// The region tracker's loop is push_vision with the tracker in place of codes + pnp: the nodes that read pnp's poses
// read the tracker's, and everything else (the RoI kept for scoring, the estimator, MPPI, the world) is push_vision's.
TEST(Graphs, TheRegionTrackerLoopSwapsTheCnnAndPnpForTheTracker) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile tracker = load("push_vision_region_tracker.pbtxt");
  const auto nodes = nodes_by_name(tracker);
  EXPECT_EQ(nodes.at("tracker").plugin(), "region_tracker");
  EXPECT_EQ(nodes.count("codes") + nodes.count("pnp"), 0u);
  EXPECT_EQ(differing_nodes(vision, tracker),
            (std::set<std::string>{"codes", "pnp", "tracker", "switch", "vision_error", "accuracy"}));
  for (const char* name : {"switch", "vision_error", "accuracy"}) {
    graph::Node a = nodes_by_name(vision).at(name), b = nodes.at(name);
    for (graph::Node* n : {&a, &b})
      for (auto& input : *n->mutable_input())
        if (input.from().rfind("pnp.", 0) == 0 || input.from().rfind("tracker.", 0) == 0) input.set_from("pose");
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, b)) << name << " differs beyond its pose source";
  }
  EXPECT_EQ(nodes.at("tracker").input(1).from(), "predictor.object_pose");
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(vision.graph.executor(), tracker.graph.executor()));
}

// Recording leaves the loop alone: record_mcap is push_vision with one node more, the recorder, and the replay's
// perception chain is push_vision's own (the same RoI, CNN and PnP settings) on the recording's streams.
TEST(Graphs, TheMcapRecordingAddsOneNodeAndItsReplayKeepsTheLoopsPerception) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile record = load("record_mcap.pbtxt");
  EXPECT_EQ(differing_nodes(vision, record), (std::set<std::string>{"record"}));
  EXPECT_EQ(nodes_by_name(record).at("record").plugin(), "mcap_recorder");
  const auto loop = nodes_by_name(vision), replay = nodes_by_name(load("replay_mcap.pbtxt"));
  for (const char* name : {"codes", "pnp"}) {
    graph::Node a = loop.at(name), b = replay.at(name);
    a.clear_input();
    b.clear_input();
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, b)) << name << " differs beyond its inputs";
  }
}

// Where an input of a node comes from ("node.port"), or empty when it is not wired.
std::string input_from(const graph::Node& node, const std::string& port) {
  for (const auto& input : node.input())
    if (input.port() == port) return input.from();
  return "";
}

std::string param_of(const graph::Node& node, const std::string& key) {
  for (const auto& p : node.param())
    if (p.key() == key) return p.value();
  return "";
}

// Nothing of a MoCap-free loop reads the world's truth: only the world itself and the drift (scoring) may.
void expect_no_truth_in_the_loop(const std::map<std::string, graph::Node>& nodes) {
  for (const auto& [name, node] : nodes) {
    if (name == "drift") continue;
    for (const auto& input : node.input()) {
      for (const char* truth : {"world.robot_pose", "world.robot_state", "world.object_pose_gt", "world.object_state_gt"})
        EXPECT_NE(input.from(), truth) << name << "." << input.port();
    }
  }
}

// The drift graph is the MoCap loop with the base's sensors switched on and the fusion and its scoring beside it:
// the loop's own nodes are push_mocap's.
TEST(Graphs, TheOdometryDriftGraphIsPushMocapWithTheSensorsOnAndTheFusionBeside) {
  const GraphFile mocap = load("push_mocap.pbtxt");
  const GraphFile drift = load("odometry_drift.pbtxt");
  EXPECT_EQ(differing_nodes(mocap, drift), (std::set<std::string>{"world", "localization", "drift"}));
  const graph::Node world = nodes_by_name(drift).at("world");
  EXPECT_EQ(param_of(world, "odometry_hz"), "50");
  EXPECT_EQ(param_of(world, "imu_hz"), "100");
  EXPECT_EQ(world.param_size(), nodes_by_name(mocap).at("world").param_size() + 2);
  EXPECT_EQ(input_from(nodes_by_name(drift).at("drift"), "estimate"), "localization.robot_pose");
}

// The vision loop on the robot's own sensors is the cold start with the robot's pose from odometry_ekf: it stamps the
// frames' camera pose, places the start region and feeds the estimator; the goal is the odometry frame's; the
// truth-frame taps go and the drift comes. The perception chain and the controller's settings are the cold start's.
TEST(Graphs, TheOdometryVisionLoopIsTheColdStartOnTheRobotsOwnSensors) {
  const GraphFile cold = load("push_vision_cold_start.pbtxt");
  const GraphFile odometry = load("push_vision_odometry.pbtxt");
  EXPECT_EQ(differing_nodes(cold, odometry),
            (std::set<std::string>{"world", "localization", "camera_pose", "roi", "start", "estimator", "mppi",
                                   "vision_error", "accuracy", "prediction_error", "drift"}));
  const auto nodes = nodes_by_name(odometry);
  for (const char* gone : {"vision_error", "accuracy", "prediction_error"}) EXPECT_EQ(nodes.count(gone), 0u) << gone;
  EXPECT_EQ(input_from(nodes.at("camera_pose"), "robot_pose"), "localization.robot_pose");
  EXPECT_EQ(input_from(nodes.at("roi"), "image"), "camera_pose.image");
  EXPECT_EQ(input_from(nodes.at("start"), "robot_pose"), "localization.robot_pose");
  EXPECT_EQ(input_from(nodes.at("estimator"), "robot_state"), "localization.robot_state");
  EXPECT_EQ(input_from(nodes.at("mppi"), "goal_pose"), "world.goal_odom");
  expect_no_truth_in_the_loop(nodes);
  for (const char* name : {"codes", "pnp", "predictor"})
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(nodes.at(name), nodes_by_name(cold).at(name)))
        << name;
}

// The MoCap-free loop is the odometry loop with the start region gone and the track and its detector in its place:
// the detector's RoI reaches the RoI node, the track's poses and track numbers reach the estimator, the RoI carries
// the prediction on the robot's motion, the push ends 0.9 m from the goal (the odometry's drift), and still nothing
// of the loop reads the world's truth (only the drift scores with it). Its soak is it with the fault on the camera
// edge and blind_motion beside it.
TEST(Graphs, TheMocapFreeLoopIsTheOdometryLoopWithATrackInPlaceOfTheStartRegion) {
  const GraphFile odometry = load("push_vision_odometry.pbtxt");
  const GraphFile mocap_free = load("push_vision_mocap_free.pbtxt");
  EXPECT_EQ(differing_nodes(odometry, mocap_free),
            (std::set<std::string>{"start", "detector", "roi", "pnp", "track", "estimator", "mppi"}));
  const auto nodes = nodes_by_name(mocap_free);
  EXPECT_EQ(nodes.count("start"), 0u);
  EXPECT_EQ(nodes.at("detector").plugin(), "cnn_detector");
  EXPECT_EQ(input_from(nodes.at("detector"), "enable"), "track.detect");
  EXPECT_EQ(input_from(nodes.at("roi"), "detection"), "detector.roi");
  EXPECT_EQ(input_from(nodes.at("roi"), "prediction"), "predictor.object_pose");
  EXPECT_EQ(param_of(nodes.at("roi"), "carry_prediction"), "true");
  EXPECT_EQ(param_of(nodes.at("mppi"), "finish_radius_m"), "0.9");
  EXPECT_EQ(nodes.at("track").plugin(), "track");
  EXPECT_EQ(input_from(nodes.at("estimator"), "object_pose"), "track.object_pose");
  EXPECT_EQ(input_from(nodes.at("estimator"), "track"), "track.track");
  expect_no_truth_in_the_loop(nodes);
  for (const char* name : {"codes", "predictor", "localization", "camera_pose"})
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(nodes.at(name), nodes_by_name(odometry).at(name)))
        << name;

  const GraphFile soak = load("soak_vision_mocap_free.pbtxt");
  EXPECT_EQ(differing_nodes(mocap_free, soak), (std::set<std::string>{"fault", "camera_pose", "blind"}));
  EXPECT_EQ(input_from(nodes_by_name(soak).at("camera_pose"), "image"), "fault.image_out");
}

// The ROS graphs read each topic through a thin source (an image source, one pose source per pose topic), and the
// robot's state that the thesis robot's graph estimates with comes from its poses through pose_velocity.
// The ROS graphs are overlays of push_vision: thin sources in place of the world, camera_pose stamping T_W_C into
// the ROS frames, pose_velocity for the robot's state; push_vision's perception chain and controller are kept as
// they are (those nodes do not differ).
TEST(Graphs, TheRosGraphsAreOverlaysOfPushVisionWithThinSources) {
  const GraphFile vision = load("push_vision.pbtxt");
  const GraphFile husky_file = load("robot_husky.pbtxt");
  EXPECT_EQ(differing_nodes(vision, husky_file),
            (std::set<std::string>{"world", "accuracy", "camera", "robot", "box", "robot_velocity", "camera_pose",
                                   "roi", "switch", "estimator", "mppi", "drive", "vision_error",
                                   "prediction_error"}));
  const auto husky = nodes_by_name(husky_file);
  EXPECT_EQ(husky.at("camera").plugin(), "ros_image_source");
  EXPECT_EQ(input_from(husky.at("camera_pose"), "image"), "camera.image");
  EXPECT_EQ(input_from(husky.at("camera_pose"), "robot_pose"), "robot.pose");
  EXPECT_EQ(input_from(husky.at("roi"), "image"), "camera_pose.image");
  EXPECT_EQ(husky.at("robot").plugin(), "ros_pose_source");
  EXPECT_EQ(param_of(husky.at("robot"), "topic"), "/vrpn_client_node/husky/pose");
  EXPECT_EQ(husky.at("box").plugin(), "ros_pose_source");
  EXPECT_EQ(param_of(husky.at("box"), "topic"), "/vrpn_client_node/box/pose");
  EXPECT_EQ(husky.at("robot_velocity").plugin(), "pose_velocity");
  EXPECT_EQ(input_from(husky.at("robot_velocity"), "robot_pose"), "robot.pose");
  EXPECT_EQ(input_from(husky.at("estimator"), "robot_state"), "robot_velocity.robot_state");
  EXPECT_EQ(input_from(husky.at("switch"), "mocap"), "box.pose");
  EXPECT_EQ(input_from(husky.at("mppi"), "goal_pose"), "");  // no world: the goal is mppi.goal

  const GraphFile perception_file = load("split_perception.pbtxt");
  for (const char* kept : {"codes", "pnp"}) EXPECT_EQ(differing_nodes(vision, perception_file).count(kept), 0u);
  const auto perception = nodes_by_name(perception_file);
  EXPECT_EQ(perception.at("camera").plugin(), "ros_image_source");
  EXPECT_EQ(input_from(perception.at("camera_pose"), "robot_pose"), "robot.pose");
  EXPECT_EQ(input_from(perception.at("roi"), "prediction"), "prediction_in.pose");
  EXPECT_EQ(param_of(perception.at("prediction_in"), "topic"), "/pushflow/prediction");
  EXPECT_EQ(perception.count("mppi"), 0u);
  const GraphFile robot_file = load("split_robot.pbtxt");
  for (const char* kept : {"world", "estimator", "mppi", "predictor"}) {
    EXPECT_EQ(differing_nodes(vision, robot_file).count(kept), 0u) << kept;
  }
  const auto robot = nodes_by_name(robot_file);
  EXPECT_EQ(robot.at("vision_in").plugin(), "ros_pose_source");
  EXPECT_EQ(input_from(robot.at("switch"), "vision"), "vision_in.pose");
  EXPECT_EQ(robot.count("pnp"), 0u);
}

// The MoCap-free Husky graph is push_vision_mocap_free on ROS as robot_husky is push_vision on ROS: the world goes,
// the ZED and the base's odometry and gyro come in through thin sources, the commands go out on the Husky's topic,
// and nothing reads an OptiTrack topic. The perception chain, the track, the estimator and the controller are the
// simulated loop's, node for node, and the ROS ends are robot_husky's.
TEST(Graphs, TheMocapFreeHuskyGraphIsTheMocapFreeLoopOnRosWithNoOptitrackTopic) {
  const GraphFile loop_file = load("push_vision_mocap_free.pbtxt");
  const GraphFile husky_file = load("robot_husky.pbtxt");
  const GraphFile free_file = load("robot_husky_mocap_free.pbtxt");
  EXPECT_EQ(differing_nodes(loop_file, free_file),
            (std::set<std::string>{"world", "drift", "camera", "base", "localization", "camera_pose", "track", "mppi",
                                   "drive"}));
  const auto nodes = nodes_by_name(free_file), loop = nodes_by_name(loop_file), husky = nodes_by_name(husky_file);
  EXPECT_EQ(nodes.count("world"), 0u);
  for (const auto& [name, node] : nodes) {
    EXPECT_NE(node.plugin(), "ros_pose_source") << name;
    for (const auto& param : node.param()) EXPECT_EQ(param.value().find("vrpn"), std::string::npos) << name;
    for (const auto& input : node.input())
      EXPECT_NE(input.from().rfind("world.", 0), 0u) << name << "." << input.port();
  }
  const graph::Node& base = nodes.at("base");
  EXPECT_EQ(base.plugin(), "ros_odometry_source");
  EXPECT_EQ(param_of(base, "odometry_topic"), "/husky_velocity_controller/odom");
  EXPECT_EQ(param_of(base, "imu_topic"), "/imu/data");
  EXPECT_EQ(nodes.at("localization").plugin(), "odometry_ekf");
  EXPECT_EQ(input_from(nodes.at("localization"), "odometry"), "base.odometry");
  EXPECT_EQ(input_from(nodes.at("localization"), "imu"), "base.imu");
  EXPECT_EQ(input_from(nodes.at("camera_pose"), "image"), "camera.image");
  EXPECT_EQ(input_from(nodes.at("camera_pose"), "robot_pose"), "localization.robot_pose");
  EXPECT_EQ(input_from(nodes.at("estimator"), "robot_state"), "localization.robot_state");
  EXPECT_EQ(input_from(nodes.at("mppi"), "goal_pose"), "");  // no world: the goal is mppi.goal
  // push_vision's chain names, and the simulated loop's nodes as they are; the ROS ends as robot_husky has them.
  for (const char* kept : {"detector", "roi", "codes", "pnp", "track", "estimator", "mppi", "predictor"})
    EXPECT_EQ(nodes.count(kept), 1u) << kept;
  for (const char* kept : {"detector", "roi", "codes", "pnp", "estimator", "predictor"})
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(nodes.at(kept), loop.at(kept))) << kept;
  for (const char* kept : {"camera", "drive"})
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(nodes.at(kept), husky.at(kept))) << kept;
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(free_file.graph.executor(), husky_file.graph.executor()));
}

}  // namespace
}  // namespace pushflow::runtime
