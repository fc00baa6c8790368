#include "mount_calibration.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace pushflow::calibrate {
namespace {

constexpr int kParams = 12;    // a local update of T_R_C (6) and of T_M_O (6)
constexpr int kResiduals = 7;  // rotation (3), translation (3), height (1)
using Params = Eigen::Matrix<double, kParams, 1>;
using Residual = Eigen::Matrix<double, kResiduals, 1>;

// T * Exp(d): d = (rotation vector, translation in T's frame).
Eigen::Isometry3d updated(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& d) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  const double angle = d.head<3>().norm();
  if (angle > 0) step.linear() = Eigen::AngleAxisd(angle, d.head<3>() / angle).toRotationMatrix();
  step.translation() = d.tail<3>();
  return T * step;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct Model {
  const CalibrationOptions& o;
  Residual residual(const CalibrationFrame& f, const Eigen::Isometry3d& X, const Eigen::Isometry3d& Y) const {
    const Eigen::Isometry3d T_W_C = f.T_W_R * X;
    const Eigen::Isometry3d by_camera = T_W_C * f.T_C_O;
    const Eigen::Isometry3d by_markers = f.T_W_M * Y;
    // Both differences in the camera's axes, where PnP's errors lie: along the optical axis (depth) and in the
    // tilts about the image axes it is less sure than across the image and about the optical axis.
    const Eigen::Matrix3d R_C_W = T_W_C.linear().transpose();
    const Eigen::Vector3d rotation_C =
        R_C_W * by_markers.linear() * rotation_vector(by_markers.linear().transpose() * by_camera.linear());
    const Eigen::Vector3d translation_C = R_C_W * (by_camera.translation() - by_markers.translation());
    const Eigen::Vector3d rotation_weights(o.tilt_weight, o.tilt_weight, 1.0);
    const Eigen::Vector3d translation_weights(1.0, 1.0, o.depth_weight);
    Residual r;
    r.head<3>() = o.metres_per_radian * rotation_weights.cwiseProduct(rotation_C);
    r.segment<3>(3) = translation_weights.cwiseProduct(translation_C);
    r(6) = o.height_weight * (by_markers.translation().z() - o.object_height_m);
    return r;
  }
};

FrameResidual frame_residual(const CalibrationFrame& f, const Eigen::Isometry3d& X, const Eigen::Isometry3d& Y) {
  const Eigen::Isometry3d by_camera = f.T_W_R * X * f.T_C_O;
  const Eigen::Isometry3d by_markers = f.T_W_M * Y;
  FrameResidual r;
  r.translation_m = (by_camera.translation() - by_markers.translation()).norm();
  r.rotation_rad = Eigen::AngleAxisd(by_markers.linear().transpose() * by_camera.linear()).angle();
  return r;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

Status calibrate_mount(const std::vector<CalibrationFrame>& frames, const Eigen::Isometry3d& T_R_C_guess,
                       const Eigen::Isometry3d& T_M_O_guess, const CalibrationOptions& options,
                       CalibrationResult* result) {
  PF_CHECK(frames.size() >= 12) << "a calibration needs at least 12 frames with a pose, got " << frames.size();
  const Model model{options};
  Eigen::Isometry3d X = T_R_C_guess, Y = T_M_O_guess;
  const auto at = [&](const Params& d, const Eigen::Isometry3d& X0, const Eigen::Isometry3d& Y0) {
    return std::make_pair(updated(X0, d.head<6>()), updated(Y0, d.tail<6>()));
  };

  result->before.clear();
  for (const CalibrationFrame& f : frames) result->before.push_back(frame_residual(f, X, Y));

  std::vector<double> weights(frames.size(), 1.0);
  const auto cost = [&](const Eigen::Isometry3d& Xc, const Eigen::Isometry3d& Yc) {
    double c = 0;
    for (size_t i = 0; i < frames.size(); ++i) c += weights[i] * model.residual(frames[i], Xc, Yc).squaredNorm();
    return c;
  };
  double lambda = 1e-3;
  Eigen::Matrix<double, kParams, kParams> H;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    // Huber weights from the frames' residuals at the current estimate (their robust spread sets the threshold).
    std::vector<double> norms(frames.size());
    for (size_t i = 0; i < frames.size(); ++i) norms[i] = model.residual(frames[i], X, Y).head<6>().norm();
    const double sigma = 1.4826 * median(norms);
    const double threshold = std::max(options.huber_sigmas * sigma, 1e-9);
    for (size_t i = 0; i < frames.size(); ++i) {
      // A frame beyond reject_sigmas is a wrong pose (a flipped box, a part of it): out of the fit altogether.
      weights[i] = norms[i] > options.reject_sigmas * sigma ? 0.0 : norms[i] <= threshold ? 1.0 : threshold / norms[i];
    }

    H.setZero();
    Params g = Params::Zero();
    constexpr double h = 1e-6;
    for (size_t i = 0; i < frames.size(); ++i) {
      const Residual r = model.residual(frames[i], X, Y);
      Eigen::Matrix<double, kResiduals, kParams> J;
      for (int k = 0; k < kParams; ++k) {
        Params d = Params::Zero();
        d(k) = h;
        const auto [Xp, Yp] = at(d, X, Y);
        const auto [Xm, Ym] = at(-d, X, Y);
        J.col(k) = (model.residual(frames[i], Xp, Yp) - model.residual(frames[i], Xm, Ym)) / (2 * h);
      }
      H += weights[i] * J.transpose() * J;
      g += weights[i] * J.transpose() * r;
    }
    const double current = cost(X, Y);
    bool improved = false;
    Params step = Params::Zero();
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, kParams, kParams> A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      step = -A.ldlt().solve(g);
      const auto [Xn, Yn] = at(step, X, Y);
      if (cost(Xn, Yn) < current) {
        X = Xn;
        Y = Yn;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved || step.norm() < 1e-10) break;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, kParams, kParams>> svd(H);
  const auto& s = svd.singularValues();
  result->conditioning = s(0) > 0 ? std::sqrt(s(kParams - 1) / s(0)) : 0;
  result->iterations = iteration;
  result->T_R_C = X;
  result->T_M_O = Y;
  result->after.clear();
  for (size_t i = 0; i < frames.size(); ++i) {
    result->after.push_back(frame_residual(frames[i], X, Y));
    result->after.back().weight = weights[i];
  }
  return Status::Ok();
}

}  // namespace pushflow::calibrate
