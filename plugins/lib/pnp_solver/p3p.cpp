#include "pnp_solver/p3p.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pushflow::pnp_solver {
namespace {

// The adjugate of a 3x3 matrix (transposed cofactors): adj(A) A = det(A) I.
Eigen::Matrix3d adjugate(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d adj;
  adj(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  adj(0, 1) = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
  adj(0, 2) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  adj(1, 0) = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
  adj(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
  adj(1, 2) = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
  adj(2, 0) = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
  adj(2, 1) = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
  adj(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  return adj;
}

// Real roots of c3 x^3 + c2 x^2 + c1 x + c0 with c3 != 0, each polished by Newton steps. Returns how many (1..3).
int solve_cubic(double c3, double c2, double c1, double c0, double roots[3]) {
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // Depressed form s^3 + p s + q = 0 with x = s - a / 3.
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double half_q = q / 2.0, third_p = p / 3.0;
  const double discriminant = half_q * half_q + third_p * third_p * third_p;
  int n = 0;
  if (discriminant > 0.0) {
    const double sq = std::sqrt(discriminant);
    roots[n++] = std::cbrt(-half_q + sq) + std::cbrt(-half_q - sq) - a / 3.0;
  } else if (third_p == 0.0) {
    roots[n++] = -a / 3.0;
  } else {
    const double r = 2.0 * std::sqrt(-third_p);
    const double cos_arg = std::clamp(-half_q / std::sqrt(-third_p * third_p * third_p), -1.0, 1.0);
    const double phi = std::acos(cos_arg) / 3.0;
    for (int k = 0; k < 3; ++k) roots[n++] = r * std::cos(phi - 2.0 * M_PI * k / 3.0) - a / 3.0;
  }
  for (int i = 0; i < n; ++i) {
    for (int it = 0; it < 2; ++it) {
      const double x = roots[i];
      const double f = ((x + a) * x + b) * x + c;
      const double df = (3.0 * x + 2.0 * a) * x + b;
      if (df == 0.0) break;
      roots[i] = x - f / df;
    }
  }
  return n;
}

// The three law-of-cosines equations f_ij = l_i^2 + l_j^2 - 2 b_ij l_i l_j - a_ij, refined by Gauss-Newton.
void refine_depths(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Eigen::Vector3d* lambda) {
  // a = (a12, a13, a23), b = (b12, b13, b23).
  Eigen::Vector3d& l = *lambda;
  for (int it = 0; it < 5; ++it) {
    const Eigen::Vector3d f(l(0) * l(0) + l(1) * l(1) - 2.0 * b(0) * l(0) * l(1) - a(0),
                            l(0) * l(0) + l(2) * l(2) - 2.0 * b(1) * l(0) * l(2) - a(1),
                            l(1) * l(1) + l(2) * l(2) - 2.0 * b(2) * l(1) * l(2) - a(2));
    if (f.cwiseAbs().maxCoeff() < 1e-15 * a.maxCoeff()) return;
    Eigen::Matrix3d j;
    j << 2.0 * (l(0) - b(0) * l(1)), 2.0 * (l(1) - b(0) * l(0)), 0.0,  //
        2.0 * (l(0) - b(1) * l(2)), 0.0, 2.0 * (l(2) - b(1) * l(0)),   //
        0.0, 2.0 * (l(1) - b(2) * l(2)), 2.0 * (l(2) - b(2) * l(1));
    const double det = j.determinant();
    if (!(std::abs(det) > 1e-300)) return;
    l -= adjugate(j) * f / det;
  }
}

}  // namespace

int solve_p3p(const std::array<Eigen::Vector3d, 3>& bearings, const std::array<Eigen::Vector3d, 3>& points,
              std::array<P3pPose, 4>* poses) {
  const Eigen::Vector3d& y1 = bearings[0];
  const Eigen::Vector3d& y2 = bearings[1];
  const Eigen::Vector3d& y3 = bearings[2];
  const Eigen::Vector3d d12 = points[0] - points[1];
  const Eigen::Vector3d d13 = points[0] - points[2];
  const Eigen::Vector3d normal = d12.cross(d13);
  const Eigen::Vector3d a(d12.squaredNorm(), d13.squaredNorm(), (points[1] - points[2]).squaredNorm());
  // A sliver triangle makes the alignment below (and the depths) ill-conditioned.
  if (!(normal.squaredNorm() > 1e-12 * a(0) * a(1))) return 0;
  const Eigen::Vector3d b(y1.dot(y2), y1.dot(y3), y2.dot(y3));

  // lambda^T M_ij lambda = a_ij for each pair; combining pairs removes the right-hand sides.
  Eigen::Matrix3d m12, m13, m23;
  m12 << 1, -b(0), 0, -b(0), 1, 0, 0, 0, 0;
  m13 << 1, 0, -b(1), 0, 0, 0, -b(1), 0, 1;
  m23 << 0, 0, 0, 0, 1, -b(2), 0, -b(2), 1;
  const Eigen::Matrix3d d1 = a(2) * m12 - a(0) * m23;
  const Eigen::Matrix3d d2 = a(2) * m13 - a(1) * m23;
  const Eigen::Matrix3d m_sum = m12 + m13 + m23;  // positive definite for distinct bearings
  const double a_sum = a.sum();

  // det(D1 + g D2) = c3 g^3 + c2 g^2 + c1 g + c0.
  const double c3 = d2.determinant();
  const double c2 = (adjugate(d2) * d1).trace();
  const double c1 = (adjugate(d1) * d2).trace();
  const double c0 = d1.determinant();
  const double scale = std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
  if (!(scale > 0.0)) return 0;

  // Candidate degenerate members of the pencil, with a second quadric of the pencil that does not vanish on it.
  double roots[3];
  int num_roots = 0;
  const bool d2_degenerate = std::abs(c3) < 1e-12 * scale;
  if (!d2_degenerate) num_roots = solve_cubic(c3, c2, c1, c0, roots);

  const Eigen::Matrix3d x_inv = (Eigen::Matrix3d() << d12, d13, normal).finished().inverse();
  int count = 0;
  for (int r = 0; r < (d2_degenerate ? 1 : num_roots) && count == 0; ++r) {
    const Eigen::Matrix3d d0 = d2_degenerate ? d2 : Eigen::Matrix3d(d1 + roots[r] * d2);
    const Eigen::Matrix3d& other = d2_degenerate ? d1 : d2;

    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(d0);
    const Eigen::Vector3d& sigma = eig.eigenvalues();  // ascending
    // The null direction is the middle one for an indefinite rank-2 matrix: sigma(0) < 0 < sigma(2).
    if (!(sigma(0) < 0.0 && sigma(2) > 0.0)) continue;
    const Eigen::Vector3d e_neg = eig.eigenvectors().col(0);
    const Eigen::Vector3d e_pos = eig.eigenvectors().col(2);
    const double s = std::sqrt(-sigma(0) / sigma(2));

    for (int sign = -1; sign <= 1; sign += 2) {
      // sigma_pos (e_pos . l)^2 + sigma_neg (e_neg . l)^2 = 0  <=>  (e_pos + sign s e_neg) . l = 0.
      const Eigen::Vector3d plane = e_pos + sign * s * e_neg;
      const Eigen::Vector3d helper = std::abs(plane(0)) < 0.9 * plane.norm() ? Eigen::Vector3d::UnitX()
                                                                            : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d e = plane.cross(helper).normalized();
      const Eigen::Vector3d f = plane.cross(e).normalized();
      // The other quadric restricted to the plane: qa t^2 + 2 qb t + qc = 0 for the ray t e + f.
      const double qa = e.dot(other * e), qb = e.dot(other * f), qc = f.dot(other * f);
      double disc = qb * qb - qa * qc;
      if (disc < 0.0) {
        if (disc < -1e-12 * (qb * qb + std::abs(qa * qc))) continue;
        disc = 0.0;
      }
      const double sq = std::sqrt(disc);
      for (int root = -1; root <= 1; root += 2) {
        Eigen::Vector3d ray;
        if (std::abs(qa) >= std::abs(qc)) {
          if (qa == 0.0) continue;
          ray = ((-qb + root * sq) / qa) * e + f;
        } else {
          ray = e + ((-qb + root * sq) / qc) * f;
        }
        const double ray_quad = ray.dot(m_sum * ray);
        if (!(ray_quad > 0.0)) continue;
        Eigen::Vector3d lambda = std::sqrt(a_sum / ray_quad) * ray;
        if (lambda.sum() < 0.0) lambda = -lambda;
        if (!(lambda.minCoeff() > 0.0)) continue;
        refine_depths(a, b, &lambda);
        if (!(lambda.minCoeff() > 0.0) || !lambda.allFinite()) continue;

        const Eigen::Vector3d p1 = lambda(0) * y1, p2 = lambda(1) * y2, p3 = lambda(2) * y3;
        const Eigen::Vector3d e12 = p1 - p2, e13 = p1 - p3;
        Eigen::Matrix3d y_mat;
        y_mat << e12, e13, e12.cross(e13);
        // Snap to the nearest rotation; the residual non-orthogonality is at noise level.
        Eigen::Quaterniond q(Eigen::Matrix3d(y_mat * x_inv));
        q.normalize();
        P3pPose& pose = (*poses)[count++];
        pose.R_C_O = q.toRotationMatrix();
        pose.t_C_O = p1 - pose.R_C_O * points[0];
        if (count == 4) return count;
      }
    }
  }
  return count;
}

}  // namespace pushflow::pnp_solver
