#pragma once
// track: the state machine of a camera loop that can lose its box and find it again (track_state_machine.h), between
// PnP and the state estimator. Per camera frame it weighs the pose PnP found, passes confident poses of a track on to
// the filter, and says in which state the track is, so that the full-frame detector runs only while the box is not
// tracked and the RoI comes from the prediction while it is. A new track keeps the detector on until the loop's
// prediction made within that track arrives: the RoI projected from a raw first pose (its height and tilt as PnP
// found them) is a worse crop than the detector's box.
//
//   inputs:  status              msg::Scalar           pnp.status: the frame's inlier count, 0 when no pose (drives)
//            correspondences     msg::Correspondences  the frame's pairs (their number, the mask cells, the camera)
//            object_pose         msg::Pose             pnp's T_W_O, sampled: used when it is the frame's own
//            object_pose_camera  msg::Pose             pnp's T_C_O, sampled: the pose's silhouette in the frame
//            prediction          msg::Pose             the loop's predicted T_W_O (a back edge), optional
//            episode             msg::EpisodeEvent     a new START goes back to searching, optional
//   outputs: object_pose         msg::Pose             the confident poses of a track, T_W_O
//            state               msg::Scalar           the state after each frame: 0 searching, 1 tracking, 2 lost
//            confidence          msg::Scalar           each frame's confidence in [0, 1] (1: every check passes)
//            track               msg::Scalar           the track's number (1, 2, ...), with the first pose of each
//            detect              msg::Scalar           1 while the next frame needs the full-frame detector: the track
//                                                      is searching or lost, or has no prediction of its own yet
//
// The evidence of a frame: PnP's inliers and their ratio to the pairs; the IoU of the CNN's object mask (the cells
// that gave pairs, each cell_px wide) with the pose's silhouette (the convex hull of the model's bounding-box corners
// projected through the frame's camera, clipped to the image); the innovation of the pose against the prediction,
// used once the prediction is newer than the track's start, and carried to the frame's time on the robot's motion
// as the RoI's is (roi/robot_motion.h). Metrics at close: frames and seconds per state, acquisitions, losses, gaps
// bridged, time to the first track, re-acquisition times (mean, max) and the mean confidence.
//
// Example config:
//   node { name: "track" plugin: "track"
//          input { port: "status" from: "pnp.status" }
//          input { port: "correspondences" from: "codes.correspondences" }
//          input { port: "object_pose" from: "pnp.object_pose" }
//          input { port: "object_pose_camera" from: "pnp.object_pose_camera" }
//          input { port: "prediction" from: "predictor.object_pose" back_edge: true } }
//   node { name: "detector" plugin: "cnn_detector" input { port: "enable" from: "track.detect" back_edge: true } ... }

#include "roi/robot_motion.h"
#include "track_state_machine.h"

#include <pushflow/pushflow.h>

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace pushflow::track {

class TrackNode : public Node {
 public:
  struct Options {
    TrackOptions track;
    std::string model = "obj_000001.ply";  // object model PLY: its bounding box is the silhouette
    double model_metres_per_unit = 0.001;  // metres per model unit
    double no_track_warn_s = 2.0;           // a warning every this many seconds without a track (0: none)
  };

  TrackNode();
  Status open(Context& ctx) override;
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  // The IoU of the pairs' cells with the silhouette of T_C_O in their frame; 0 when it cannot be computed.
  double mask_iou(const msg::Correspondences& pairs, const msg::Pose& T_C_O) const;
  // While no track has the box: every no_track_warn_s of frames, a warning with the best frame's evidence against
  // the bounds, so that a loop that stands still says why.
  void warn_while_untracked(ProcessContext& ctx, const FrameEvidence& frame, const TrackStep& step);

  Options options_;
  InputPort<msg::Scalar> status_;
  InputPort<msg::Correspondences> correspondences_;
  InputPort<msg::Pose> object_pose_, object_pose_camera_, prediction_;
  InputPort<msg::EpisodeEvent> episode_;
  OutputPort<msg::Pose> out_;
  OutputPort<msg::Scalar> state_, confidence_, track_, detect_;

  std::array<Eigen::Vector3d, 8> corners_O_;
  std::optional<TrackStateMachine> machine_;
  roi::RobotMotion robot_motion_;  // the robot's poses from the frames' cameras
  std::optional<int64_t> track_start_ns_;
  int64_t tracks_ = 0;
  std::optional<int64_t> untracked_since_ns_;  // since when no track has the box
  int64_t warn_at_ns_ = 0;                     // ... and when the next warning is due
  FrameEvidence best_;                         // the most confident frame since the last warning
  double best_confidence_ = -1.0;
};

}  // namespace pushflow::track
