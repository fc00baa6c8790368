#pragma once
// pose_error: compares a pose stream (an estimate or a prediction) with the ground truth read at the same time, and
// records the translational and rotational errors as run metrics (mean, and their maxima), e.g. the predictor's
// t+1 pose against the simulated box.
//
//   estimate (Pose, drives) --+
//   truth (Pose) -------------+--> pose_error --> translation_error_m (Scalar, per estimate)
//                                              --> run metrics at close: translation_error_m, rotation_error_deg,
//                                                  max_translation_error_m, max_rotation_error_deg
//
// Example graph snippet:
//   node { name: "prediction_error" plugin: "pose_error"
//          input { port: "estimate" from: "predictor.object_pose" }
//          input { port: "truth" from: "world.object_pose_gt" } }

#include <pushflow/pushflow.h>

#include <cstdint>

namespace pushflow {

class PoseError : public Node {
 public:
  struct Options {
    bool planar = true;  // compare x, y and yaw only (pushing on a plane); else 3-D position and rotation angle
  };

  PoseError();
  Status process(ProcessContext& ctx) override;
  Status close(Context& ctx) override;

 private:
  Options options_;
  InputPort<msg::Pose> estimate_, truth_;
  OutputPort<msg::Scalar> error_;
  double sum_translation_ = 0, sum_rotation_ = 0, max_translation_ = 0, max_rotation_ = 0;
  int64_t count_ = 0;
};

}  // namespace pushflow
