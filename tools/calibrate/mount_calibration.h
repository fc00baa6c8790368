#pragma once
// The camera mount T_R_C and the box marker's offset T_M_O, estimated jointly from frames in which the camera saw
// the box (T_C_O, the estimator's own CNN + PnP pose) while motion capture tracked the robot (T_W_R) and the box's
// markers (T_W_M). Each frame says the same box pose two ways:
//
//   T_W_R T_R_C T_C_O  =  T_W_M T_M_O
//
// (the robot-world / hand-eye problem AX = YB). calibrate_mount() finds the X = T_R_C and Y = T_M_O that bring the
// two sides together over all frames, by robust least squares (Levenberg-Marquardt on a 12-parameter local
// update of both, Huber weights from the residuals' own spread, and frames far beyond it left out, so that a frame
// where PnP found a wrong pose does not pull the fit). The residual of a frame is the difference of the two poses: translation in W (m) and the rotation
// angle between them, weighted by `metres_per_radian`.
//
// A ground robot and a box on the floor move in the plane, and then one direction is not seen at all: raising the
// camera and the marker offset by the same height changes nothing. The box standing on the floor fixes it: the model
// frame's height in W is known (`object_height_m`: the floor's height plus the model origin's height above the
// model's bottom face), and every frame's T_W_M T_M_O is held to it.
//
// Threading: thread-compatible (a function on values).

#include <pushflow/status.h>

#include <Eigen/Geometry>

#include <vector>

namespace pushflow::calibrate {

struct CalibrationFrame {
  Eigen::Isometry3d T_W_R;  // motion capture: the robot
  Eigen::Isometry3d T_W_M;  // motion capture: the box's marker frame
  Eigen::Isometry3d T_C_O;  // the camera's estimate of the box
};

struct CalibrationOptions {
  double metres_per_radian = 0.1;  // weight of a rotation residual against a translation one
  double depth_weight = 0.3;       // weight of the translation residual along the optical axis (PnP's depth)
  double tilt_weight = 0.5;        // weight of the rotation residual about the image axes (against the optical)
  double object_height_m = 0.0;    // the model frame's height in W while the box stands on the floor
  double height_weight = 3.0;      // weight of that height residual against the translation residual
  int max_iterations = 100;
  double huber_sigmas = 2.0;       // Huber threshold, in robust standard deviations of the frames' residuals
  double reject_sigmas = 4.0;      // frames beyond this many are left out (weight 0), at every iteration
};

// One frame's disagreement between the two sides.
struct FrameResidual {
  double translation_m = 0;
  double rotation_rad = 0;
  double weight = 1;  // the final Huber weight (small: an outlier)
};

struct CalibrationResult {
  Eigen::Isometry3d T_R_C = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_M_O = Eigen::Isometry3d::Identity();
  std::vector<FrameResidual> before, after;  // per frame, at the initial guesses and at the solution
  int iterations = 0;
  // The weakest direction of the fit: the smallest singular value of the weighted Jacobian over the largest (0: a
  // direction the frames do not constrain at all).
  double conditioning = 0;
};

// Starts from T_R_C_guess (a drawing's mount) and T_M_O_guess (usually the identity). Error for fewer than 12
// frames.
Status calibrate_mount(const std::vector<CalibrationFrame>& frames, const Eigen::Isometry3d& T_R_C_guess,
                       const Eigen::Isometry3d& T_M_O_guess, const CalibrationOptions& options,
                       CalibrationResult* result);

}  // namespace pushflow::calibrate
