// Newton polish of the general IK's roots, the chain's pose and its Jacobian
// (ik_general.hpp). Every root a search finds is polished here: the searches bracket a
// root to about 1e-12 in the searched angle, the polish brings the whole pose within
// 1e-12 (spec/robots.md: every returned solution reaches the pose within 1e-9).
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "ik/ik_common.hpp"
#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {

Rows rows_of(const DhModel& dh) {
  Rows rows;
  for (int i = 0; i < kDof; ++i) {
    const DhRow& r = dh.rows[size_t(i)];
    rows[size_t(i)] = Row{r.d, r.a, std::cos(r.alpha), std::sin(r.alpha)};
  }
  return rows;
}

Pose row_transform(const Row& r, double theta) {
  Pose T = Pose::Identity();
  const double ct = std::cos(theta), st = std::sin(theta);
  T.matrix() << ct, -st * r.ca, st * r.sa, r.a * ct, st, ct * r.ca, -ct * r.sa, r.a * st, 0, r.sa, r.ca, r.d, 0, 0, 0, 1;
  return T;
}

namespace {

// Frames 0..6 of the chain.
void frames(const Rows& rows, const Thetas& t, std::array<Pose, kDof + 1>& T) {
  T[0] = Pose::Identity();
  for (int i = 0; i < kDof; ++i) T[size_t(i + 1)] = T[size_t(i)] * row_transform(rows[size_t(i)], t[size_t(i)]);
}

// Geometric Jacobian at point p, in frame 0: column i = (z_{i-1} x (p - o_{i-1}), z_{i-1}).
Matrix6d jacobian_at(const std::array<Pose, kDof + 1>& T, const Eigen::Vector3d& p) {
  Matrix6d J;
  for (int i = 0; i < kDof; ++i) {
    const Eigen::Vector3d z = T[size_t(i)].linear().col(2), o = T[size_t(i)].translation();
    J.block<3, 1>(0, i) = z.cross(p - o);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

// The rotation vector of R (axis times angle), accurate near 0 and pi. Near 0 (the polish's
// usual case) it is the skew part of R, (R - R^T)^v / 2 = sin(angle) axis, whose relative
// error angle^2 / 6 is below 2e-7 there; elsewhere Eigen's angle-axis.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d w(0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)), 0.5 * (R(1, 0) - R(0, 1)));
  if (w.squaredNorm() < 1e-6 && R.trace() > 0) return w;
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

Pose chain_pose(const Rows& rows, const Pose& frame6_to_tool, const Thetas& t) {
  Pose T = Pose::Identity();
  for (int i = 0; i < kDof; ++i) T = T * row_transform(rows[size_t(i)], t[size_t(i)]);
  return T * frame6_to_tool;
}

PolishResult polish(const Rows& rows, const Pose& frame6_to_tool, const Pose& target, Thetas& t, int max_iterations,
                    double tol, const Thetas* known, int n_known, double duplicate) {
  PolishResult r;
  std::array<Pose, kDof + 1> T;
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    frames(rows, t, T);
    const Pose tool = T[kDof] * frame6_to_tool;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - tool.translation();
    e.tail<3>() = rotation_vector(target.linear() * tool.linear().transpose());
    r.position_error = e.head<3>().norm();
    r.rotation_error = e.tail<3>().norm();
    const double size = r.position_error + r.rotation_error;
    // Stop once within a hundredth of the tolerance, or when a step no longer helps (the
    // last few ulps, or no convergence).
    if ((r.position_error < 1e-2 * tol && r.rotation_error < 1e-2 * tol) || it >= max_iterations ||
        !(size < previous)) {
      r.flange_jacobian = jacobian_at(T, T[kDof].translation());
      break;
    }
    previous = size;
    ++r.iterations;
    const Matrix6d J = jacobian_at(T, tool.translation());
    // Levenberg-Marquardt: a damping of the error's size keeps a step near a singularity
    // bounded and vanishes quadratically as the root is approached.
    Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    H.diagonal().array() += 1e-3 * size * size + 1e-30;
    const Eigen::Matrix<double, 6, 1> step = H.ldlt().solve(J.transpose() * e);
    for (int i = 0; i < kDof; ++i) t[size_t(i)] += step[i];
    for (int k = 0; k < n_known; ++k)
      if (within_wrapped(known[k], t, duplicate)) {
        r.duplicate = true;
        return r;
      }
  }
  r.converged = r.position_error <= tol && r.rotation_error <= tol;
  return r;
}

Matrix6d scaled_jacobian(const Rows& rows, const Thetas& t, double length) {
  std::array<Pose, kDof + 1> T;
  frames(rows, t, T);
  Matrix6d J = jacobian_at(T, T[kDof].translation());
  J.topRows<3>() /= length;
  return J;
}

bool smallest_singular_value_above(const Matrix6d& J, double sigma) {
  Matrix6d G = J.transpose() * J;  // its eigenvalues are the squared singular values of J
  G.diagonal().array() -= sigma * sigma;
  const Eigen::LLT<Matrix6d> llt(G);
  return llt.info() == Eigen::Success;
}

double smallest_singular_value(const Matrix6d& J) {
  const Eigen::JacobiSVD<Matrix6d> svd(J);
  return svd.singularValues()[kDof - 1];
}

}  // namespace weldcpp::ik_general
