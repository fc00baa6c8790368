#include "pnp_solver/pose_refiner.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace pushflow::pnp {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Evaluation {
  double cost = 0.0;  // sum of squared pixel residuals
  Matrix6d jtj;
  Vector6d jtr;
};

// Cost and normal equations at (R, t). A point at or behind the camera makes the cost infinite.
Evaluation evaluate(const PinholeCamera& cam, const double* u, const double* v, const double* x, const double* y,
                    const double* z, int n, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Evaluation e;
  e.jtj.setZero();
  e.jtr.setZero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = R * Eigen::Vector3d(x[i], y[i], z[i]) + t;
    if (!(p.z() > 1e-9)) {
      e.cost = std::numeric_limits<double>::infinity();
      return e;
    }
    const double iz = 1.0 / p.z();
    const double xn = p.x() * iz, yn = p.y() * iz;
    const double ru = cam.fx * xn + cam.cx - u[i];
    const double rv = cam.fy * yn + cam.cy - v[i];
    e.cost += ru * ru + rv * rv;
    // d(residual)/d(w, v) for the left increment; see the header.
    Vector6d ju, jv;
    ju << -cam.fx * xn * yn, cam.fx * (1.0 + xn * xn), -cam.fx * yn, cam.fx * iz, 0.0, -cam.fx * iz * xn;
    jv << -cam.fy * (1.0 + yn * yn), cam.fy * xn * yn, cam.fy * xn, 0.0, cam.fy * iz, -cam.fy * iz * yn;
    e.jtj.noalias() += ju * ju.transpose() + jv * jv.transpose();
    e.jtr.noalias() += ju * ru + jv * rv;
  }
  return e;
}

}  // namespace

RefineStats refine_pose_lm(const PinholeCamera& camera, const double* u, const double* v, const double* x,
                           const double* y, const double* z, int n, int max_iterations, Eigen::Matrix3d* R_C_O,
                           Eigen::Vector3d* t_C_O) {
  RefineStats stats;
  if (n <= 0) return stats;
  Eigen::Matrix3d R = *R_C_O;
  Eigen::Vector3d t = *t_C_O;
  Evaluation current = evaluate(camera, u, v, x, y, z, n, R, t);
  if (!std::isfinite(current.cost)) {
    stats.rms_px = std::numeric_limits<double>::infinity();
    return stats;
  }
  double damping = 1e-4;  // relative to the diagonal; starts close to Gauss-Newton
  for (int it = 0; it < max_iterations; ++it) {
    ++stats.iterations;
    Matrix6d a = current.jtj;
    a.diagonal() *= (1.0 + damping);
    const Vector6d delta = a.ldlt().solve(-current.jtr);
    if (!delta.allFinite()) break;
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d dR =
        angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R_new = dR * R;
    const Eigen::Vector3d t_new = dR * t + delta.tail<3>();
    Evaluation candidate = evaluate(camera, u, v, x, y, z, n, R_new, t_new);
    if (candidate.cost < current.cost) {
      const double decrease = current.cost - candidate.cost;
      R = R_new;
      t = t_new;
      current = candidate;
      damping = std::max(damping * 0.1, 1e-9);
      if (decrease <= 1e-10 * current.cost || delta.norm() < 1e-12) {
        stats.converged = true;
        break;
      }
    } else {
      damping *= 10.0;
      if (damping > 1e6) {
        stats.converged = true;  // no step decreases the cost: a minimum up to numerical precision
        break;
      }
    }
  }
  *R_C_O = R;
  *t_C_O = t;
  stats.rms_px = std::sqrt(current.cost / n);
  return stats;
}

}  // namespace pushflow::pnp
