// track: the state machine's transitions (searching -> tracking -> lost -> tracking, lost -> searching), the
// confidence and its checks, the statistics; the node's mask agreement on a rendered silhouette, its outputs per
// frame, the new-track number and the reset at an episode START.

#include "track_node.h"
#include "track_state_machine.h"

#include <pushflow/testing/fake_process_context.h>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

namespace pushflow::track {
namespace {

constexpr int64_t kFrameNs = 66'666'667;  // 15 Hz

// A frame whose evidence passes every check, the box at (x, y, yaw).
FrameEvidence good_frame(double x = 1.0, double y = 0.0, double yaw = 0.0) {
  FrameEvidence f;
  f.has_pose = true;
  f.pose = Eigen::Vector3d(x, y, yaw);
  f.inliers = 200;
  f.correspondences = 300;
  f.mask_iou = 0.8;
  return f;
}

FrameEvidence no_pose() { return FrameEvidence{}; }

TEST(TrackConfidence, IsTheWeakestCheckAsAFractionOfItsBound) {
  TrackOptions o;
  o.min_inlier_ratio = 0.5;
  o.min_mask_iou = 0.5;  // 30 inliers, ratio 0.5, IoU 0.5, 0.15 m, 0.35 rad
  EXPECT_DOUBLE_EQ(confidence(good_frame(), o), 1.0);
  FrameEvidence f = good_frame();
  f.inliers = 15;  // half the inliers needed, ratio 0.05
  EXPECT_NEAR(confidence(f, o), 0.1, 1e-12);
  f = good_frame();
  f.mask_iou = 0.25;
  EXPECT_NEAR(confidence(f, o), 0.5, 1e-12);
  f = good_frame();
  f.prediction = Eigen::Vector3d(1.3, 0.0, 0.0);  // 0.3 m off: twice the bound
  EXPECT_NEAR(confidence(f, o), 0.5, 1e-12);
  f.prediction = Eigen::Vector3d(1.0, 0.0, 2 * M_PI - 0.1);  // the yaw wraps: 0.1 rad off
  EXPECT_DOUBLE_EQ(confidence(f, o), 1.0);
  EXPECT_DOUBLE_EQ(confidence(no_pose(), o), 0.0);
  f = good_frame();
  f.pose.x() = NAN;
  EXPECT_DOUBLE_EQ(confidence(f, o), 0.0);
}

TEST(TrackStateMachine, StartsSearchingAndAcquiresAfterTwoConsistentConfidentFrames) {
  TrackStateMachine m{TrackOptions{}};
  EXPECT_EQ(m.state(), TrackState::kSearching);
  TrackStep s = m.update(0, no_pose());
  EXPECT_EQ(s.state, TrackState::kSearching);
  EXPECT_FALSE(s.pass_pose);
  s = m.update(kFrameNs, good_frame(1.0));
  EXPECT_EQ(s.state, TrackState::kSearching);  // one frame starts no track
  EXPECT_FALSE(s.pass_pose);
  s = m.update(2 * kFrameNs, good_frame(3.0));  // confident but 2 m away: the acquisition starts over
  EXPECT_EQ(s.state, TrackState::kSearching);
  s = m.update(3 * kFrameNs, good_frame(3.02));
  EXPECT_EQ(s.state, TrackState::kTracking);
  EXPECT_TRUE(s.pass_pose);
  EXPECT_TRUE(s.new_track);
  EXPECT_EQ(m.stats().acquisitions, 1);
  ASSERT_TRUE(m.stats().first_acquisition_s.has_value());
  EXPECT_NEAR(*m.stats().first_acquisition_s, 3 * kFrameNs * 1e-9, 1e-9);
}

TEST(TrackStateMachine, WhileTrackingPassesConfidentPosesNearThePredictionOnly) {
  TrackStateMachine m{TrackOptions{}};
  m.update(0, good_frame(1.0));
  m.update(kFrameNs, good_frame(1.0));
  ASSERT_EQ(m.state(), TrackState::kTracking);
  FrameEvidence f = good_frame(1.05);
  f.prediction = Eigen::Vector3d(1.04, 0.0, 0.0);
  TrackStep s = m.update(2 * kFrameNs, f);
  EXPECT_TRUE(s.pass_pose);
  EXPECT_FALSE(s.new_track);
  f = good_frame(1.6);  // a pose 0.5 m from the prediction: not passed, the track is kept
  f.prediction = Eigen::Vector3d(1.1, 0.0, 0.0);
  s = m.update(3 * kFrameNs, f);
  EXPECT_FALSE(s.pass_pose);
  EXPECT_EQ(s.state, TrackState::kTracking);
  EXPECT_LT(s.confidence, 1.0);
  // Without a prediction the track's last pose (1.05) is the reference.
  s = m.update(4 * kFrameNs, good_frame(1.1));
  EXPECT_TRUE(s.pass_pose);
  s = m.update(5 * kFrameNs, good_frame(1.5));
  EXPECT_FALSE(s.pass_pose);
}

TEST(TrackStateMachine, IsLostAfterLoseAfterSecondsWithoutAConfidentFrameAndReacquires) {
  TrackOptions o;
  o.lose_after_s = 0.3;
  TrackStateMachine m{o};
  m.update(0, good_frame());
  m.update(kFrameNs, good_frame());  // tracking from 0.067 s
  int64_t t = kFrameNs;
  for (int k = 0; k < 4; ++k) {  // 0.27 s of frames without a pose: still tracking
    t += kFrameNs;
    EXPECT_EQ(m.update(t, no_pose()).state, TrackState::kTracking) << k;
  }
  t += kFrameNs;  // 0.33 s since the last confident frame
  EXPECT_EQ(m.update(t, no_pose()).state, TrackState::kLost);
  EXPECT_EQ(m.stats().losses, 1);
  const int64_t lost_at = t;
  // Found again elsewhere (the prediction is not asked while lost): two consistent frames make a new track.
  t += kFrameNs;
  FrameEvidence f = good_frame(2.0, 1.0, 0.5);
  f.prediction = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_EQ(m.update(t, f).state, TrackState::kLost);
  t += kFrameNs;
  f.pose.x() = 2.01;
  const TrackStep s = m.update(t, f);
  EXPECT_EQ(s.state, TrackState::kTracking);
  EXPECT_TRUE(s.new_track);
  ASSERT_EQ(m.stats().reacquisition_s.size(), 1u);
  EXPECT_NEAR(m.stats().reacquisition_s[0], 1e-9 * (t - lost_at), 1e-12);
  EXPECT_EQ(m.stats().acquisitions, 2);
}

TEST(TrackStateMachine, AConfidentFrameWhereTheTrackHasTheBoxBridgesACameraGap) {
  TrackStateMachine m{TrackOptions{}};
  m.update(0, good_frame());
  m.update(kFrameNs, good_frame());
  // One second without frames (a blackout), then the box where the prediction has it: the track goes on.
  int64_t t = kFrameNs + 1'000'000'000;
  FrameEvidence f = good_frame(1.05);
  f.prediction = Eigen::Vector3d(1.0, 0.0, 0.0);
  TrackStep s = m.update(t, f);
  EXPECT_EQ(s.state, TrackState::kTracking);
  EXPECT_TRUE(s.pass_pose);
  EXPECT_FALSE(s.new_track);
  EXPECT_EQ(m.stats().gaps_bridged, 1);
  EXPECT_EQ(m.stats().losses, 0);
  // The next gap ends on the box 0.5 m from the prediction: lost at that frame, which starts the new track's
  // acquisition (it is confident against nothing).
  t += 1'000'000'000;
  f = good_frame(1.6);
  f.prediction = Eigen::Vector3d(1.1, 0.0, 0.0);
  s = m.update(t, f);
  EXPECT_EQ(s.state, TrackState::kLost);
  EXPECT_FALSE(s.pass_pose);
  EXPECT_DOUBLE_EQ(s.confidence, 1.0);
  EXPECT_EQ(m.stats().losses, 1);
  s = m.update(t += kFrameNs, good_frame(1.61));
  EXPECT_EQ(s.state, TrackState::kTracking);
  EXPECT_TRUE(s.new_track);
  // A gap that ends on a frame without a pose: lost.
  EXPECT_EQ(m.update(t += 1'000'000'000, no_pose()).state, TrackState::kLost);
  EXPECT_EQ(m.stats().gaps_bridged, 1);
}

TEST(TrackStateMachine, ALostTrackGoesBackToSearchingAfterSearchAfterSeconds) {
  TrackOptions o;
  o.lose_after_s = 0.1;
  o.search_after_s = 0.5;
  TrackStateMachine m{o};
  m.update(0, good_frame());
  m.update(kFrameNs, good_frame());
  int64_t t = kFrameNs;
  while (m.state() != TrackState::kLost) m.update(t += kFrameNs, no_pose());
  const int64_t lost_at = t;
  while (m.state() == TrackState::kLost) m.update(t += kFrameNs, no_pose());
  EXPECT_EQ(m.state(), TrackState::kSearching);
  EXPECT_GT(1e-9 * (t - lost_at), 0.5);
  EXPECT_LT(1e-9 * (t - lost_at), 0.5 + 1e-9 * kFrameNs + 1e-9);
  // Found from searching: an acquisition, not a re-acquisition.
  m.update(t += kFrameNs, good_frame());
  m.update(t += kFrameNs, good_frame());
  EXPECT_EQ(m.state(), TrackState::kTracking);
  EXPECT_TRUE(m.stats().reacquisition_s.empty());
  EXPECT_EQ(m.stats().acquisitions, 2);
}

TEST(TrackStateMachine, CountsFramesAndSecondsPerState) {
  TrackStateMachine m{TrackOptions{}};
  m.update(0, no_pose());                      // searching
  m.update(kFrameNs, good_frame());            // searching (1 of 2)
  m.update(2 * kFrameNs, good_frame());        // tracking
  m.update(3 * kFrameNs, good_frame());        // tracking
  const TrackStats& s = m.stats();
  EXPECT_EQ(s.frames[static_cast<int>(TrackState::kSearching)], 2);
  EXPECT_EQ(s.frames[static_cast<int>(TrackState::kTracking)], 2);
  EXPECT_NEAR(s.seconds[static_cast<int>(TrackState::kSearching)], 2e-9 * kFrameNs, 1e-12);
  EXPECT_NEAR(s.seconds[static_cast<int>(TrackState::kTracking)], 1e-9 * kFrameNs, 1e-12);
}

TEST(TrackStateMachine, AcquireFramesOneStartsATrackAtTheFirstConfidentFrame) {
  TrackOptions o;
  o.acquire_frames = 1;
  TrackStateMachine m{o};
  EXPECT_TRUE(m.update(0, good_frame()).new_track);
}

// The node, on a 640 x 360 camera with the box 1.5 m ahead: the mask cells are the pixels of its rendered
// silhouette (1 px cells).
class TrackNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(node_.open(ctx_).ok());
    camera_.set_width(640);
    camera_.set_height(360);
    camera_.set_fx(400);
    camera_.set_fy(400);
    camera_.set_cx(319.5);
    camera_.set_cy(179.5);
  }

  static Eigen::Isometry3d box_in_camera(double x_m) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << x_m, 0.0, 1.5;
    T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return T;
  }

  // Pairs at each pixel centre of the silhouette of the default box (obj_000001) at T_C_O.
  msg::Correspondences silhouette_pairs(const Eigen::Isometry3d& T_C_O) const {
    cv::Mat mask = cv::Mat::zeros(360, 640, CV_8U);
    std::vector<cv::Point> corners;
    const double hx = 0.5 * box_m_.x(), hy = 0.5 * box_m_.y(), hz = 0.5 * box_m_.z();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = T_C_O * Eigen::Vector3d(k & 1 ? hx : -hx, k & 2 ? hy : -hy, k & 4 ? hz : -hz);
      corners.emplace_back(static_cast<int>(std::lround(400 * p.x() / p.z() + 319.5)),
                           static_cast<int>(std::lround(400 * p.y() / p.z() + 179.5)));
    }
    std::vector<cv::Point> hull;
    cv::convexHull(corners, hull);
    cv::fillConvexPoly(mask, hull, 255);
    msg::Correspondences pairs;
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u)
        if (mask.at<uint8_t>(v, u)) {
          msg::Correspondence* c = pairs.add_pair();
          c->set_u(u);
          c->set_v(v);
        }
    pairs.set_cell_px(1.0);
    *pairs.mutable_camera() = camera_;
    return pairs;
  }

  // One frame at stamp_ns: PnP found T_C_O (= T_W_O, the camera at the world origin) with `inliers` of the pairs.
  void frame(int64_t stamp_ns, const msg::Correspondences& pairs, const Eigen::Isometry3d* T_C_O, int inliers) {
    ctx_.set_stamp_ns(stamp_ns);
    ctx_.set_input("correspondences", pairs, stamp_ns);
    ctx_.set_input("status", scalar(inliers), stamp_ns);
    if (T_C_O) {
      ctx_.set_input("object_pose", pose_to_msg(*T_C_O, stamp_ns, "W", "O"), stamp_ns);
      ctx_.set_input("object_pose_camera", pose_to_msg(*T_C_O, stamp_ns, "C", "O"), stamp_ns);
    }
    ASSERT_TRUE(ctx_.fire(node_).ok());
  }

  static msg::Scalar scalar(double v) {
    msg::Scalar s;
    s.set_value(v);
    return s;
  }

  double last(const char* port) const { return ctx_.last_output<msg::Scalar>(port)->value(); }

  TrackNode node_;
  testing::FakeProcessContext ctx_{node_};
  msg::CameraInfo camera_;
  Eigen::Vector3d box_m_{0.49, 0.33, 0.365};  // obj_000001's bounding box, m
};

TEST_F(TrackNodeTest, AMaskOnThePosesSilhouetteIsConfidentAndStartsATrack) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const msg::Correspondences pairs = silhouette_pairs(T);
  const int n = pairs.pair_size();
  frame(0, pairs, &T, n * 9 / 10);
  EXPECT_DOUBLE_EQ(last("confidence"), 1.0);
  EXPECT_DOUBLE_EQ(last("state"), 0.0);  // searching: one frame starts no track
  EXPECT_TRUE(ctx_.outputs<msg::Pose>("object_pose").empty());
  frame(kFrameNs, pairs, &T, n * 9 / 10);
  EXPECT_DOUBLE_EQ(last("state"), 1.0);
  ASSERT_EQ(ctx_.outputs<msg::Pose>("object_pose").size(), 1u);
  EXPECT_EQ(ctx_.outputs<msg::Pose>("object_pose")[0].first, kFrameNs);
  ASSERT_EQ(ctx_.outputs<msg::Scalar>("track").size(), 1u);
  EXPECT_DOUBLE_EQ(last("track"), 1.0);
}

// The detector is asked for while searching, and for a new track until a prediction made within it arrives; an
// older prediction (from before the track) does not count.
TEST_F(TrackNodeTest, DetectStaysOnUntilTheTrackHasAPredictionOfItsOwn) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const msg::Correspondences pairs = silhouette_pairs(T);
  ctx_.set_input("prediction", pose_to_msg(T, 0, "W", "O"), 0);  // before the track
  frame(0, pairs, &T, pairs.pair_size());
  EXPECT_DOUBLE_EQ(last("detect"), 1.0);  // searching
  frame(kFrameNs, pairs, &T, pairs.pair_size());
  ASSERT_DOUBLE_EQ(last("state"), 1.0);
  EXPECT_DOUBLE_EQ(last("detect"), 1.0);  // tracking, but no prediction of its own yet
  frame(2 * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_DOUBLE_EQ(last("detect"), 1.0);
  ctx_.set_input("prediction", pose_to_msg(T, 2 * kFrameNs + 1, "W", "O"), 2 * kFrameNs + 1);
  frame(3 * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_DOUBLE_EQ(last("detect"), 0.0);
  EXPECT_EQ(ctx_.outputs<msg::Scalar>("detect").size(), 4u);  // one per frame
}

TEST_F(TrackNodeTest, AMaskBesideThePosesSilhouetteIsNotConfident) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const Eigen::Isometry3d beside = box_in_camera(0.5);  // the mask where the box is not
  const msg::Correspondences pairs = silhouette_pairs(beside);
  for (int k = 0; k < 4; ++k) frame(k * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_LT(last("confidence"), 0.2);
  EXPECT_DOUBLE_EQ(last("state"), 0.0);
  EXPECT_TRUE(ctx_.outputs<msg::Pose>("object_pose").empty());
}

TEST_F(TrackNodeTest, APoseOfAnotherFrameIsNotTheFramesOwn) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const msg::Correspondences pairs = silhouette_pairs(T);
  frame(0, pairs, &T, pairs.pair_size());
  frame(kFrameNs, pairs, nullptr, 0);  // PnP found nothing: the pose at 0 is still held, and not used
  EXPECT_DOUBLE_EQ(last("confidence"), 0.0);
  EXPECT_DOUBLE_EQ(last("state"), 0.0);
}

// A box in view that never starts a track (here: too few of the pairs are inliers) is not a silent stand-still:
// every no_track_warn_s of frames the node warns with the best frame's evidence against the bounds.
TEST_F(TrackNodeTest, WithoutATrackItWarnsEveryFewSecondsWithTheBestFramesEvidence) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const msg::Correspondences pairs = silhouette_pairs(T);
  const int inliers = pairs.pair_size() / 20;  // a ratio of 0.05, under the bound of 0.1
  for (int k = 0; k <= 45; ++k) frame(k * kFrameNs, pairs, &T, inliers);  // 3 s at 15 Hz
  const std::string log = ctx_.log_text();
  size_t warnings = 0;
  for (size_t at = log.find("warning "); at != std::string::npos; at = log.find("warning ", at + 1)) ++warnings;
  EXPECT_EQ(warnings, 1u) << log;
  EXPECT_NE(log.find("searching for 2.0 s"), std::string::npos) << log;
  EXPECT_NE(log.find("ratio 0.050 (min 0.100)"), std::string::npos) << log;
  EXPECT_DOUBLE_EQ(last("state"), 0.0);

  frame(46 * kFrameNs, pairs, &T, pairs.pair_size());  // a track starts: no warning while it has the box
  frame(47 * kFrameNs, pairs, &T, pairs.pair_size());
  ASSERT_DOUBLE_EQ(last("state"), 1.0);
  for (int k = 48; k <= 80; ++k) frame(k * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_EQ(ctx_.log_text().find("warning ", log.size()), std::string::npos) << ctx_.log_text();
}

TEST_F(TrackNodeTest, AnEpisodeStartGoesBackToSearchingAndCountsTheNextTrack) {
  const Eigen::Isometry3d T = box_in_camera(0.0);
  const msg::Correspondences pairs = silhouette_pairs(T);
  frame(0, pairs, &T, pairs.pair_size());
  frame(kFrameNs, pairs, &T, pairs.pair_size());
  ASSERT_DOUBLE_EQ(last("state"), 1.0);
  msg::EpisodeEvent start;
  start.set_kind(msg::EpisodeEvent::START);
  ctx_.set_input("episode", start, 2 * kFrameNs);
  frame(2 * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_DOUBLE_EQ(last("state"), 0.0);
  frame(3 * kFrameNs, pairs, &T, pairs.pair_size());
  EXPECT_DOUBLE_EQ(last("state"), 1.0);
  EXPECT_DOUBLE_EQ(last("track"), 2.0);
  ASSERT_TRUE(node_.close(ctx_).ok());
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("acquisitions"), 2.0);
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("frames_tracking"), 2.0);
  EXPECT_DOUBLE_EQ(ctx_.metrics().at("frames_searching"), 2.0);
}

}  // namespace
}  // namespace pushflow::track
