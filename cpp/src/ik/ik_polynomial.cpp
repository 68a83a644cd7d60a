// The general IK's polynomial method (ik_general.hpp, Method::kPolynomial), for arms where
// no pair of end axes meets: the elimination of Raghavan and Roth (1993) as Manocha and
// Canny (1994) solve it, every solution from one eigenproblem instead of a 2D search.
//
// The loop A3 A4 A5 = A2^-1 A1^-1 T06 A6^-1: the z axis and the origin of both sides are
// free of theta_6 (A6^-1 ends with Rz(-theta_6)). From those two vectors (l, p), the 14
// quantities p, l, p.p, p.l, p x l, (p.p) l - 2 (p.l) p are, on the left, combinations of the
// 27 products (1, s3, c3) x (s4 s5, s4 c5, c4 s5, c4 c5, s4, c4, s5, c5, 1) (a constant
// 14 x 27 matrix P, the arm's alone), and on the right of the same 9 products of joints 1
// and 2 (a 14 x 9 matrix Q that the pose sets). Rather than the symbolic expansions, both
// matrices are read off by interpolation: a trigonometric polynomial of degree 1 in each
// angle is fixed exactly by its values at 0, 2 pi / 3 and 4 pi / 3, so P comes from 27
// evaluations of the left side (once per arm) and Q from 9 of the right side (per pose).
//
// The 6 combinations of the 14 equations that annihilate Q's 8 non-constant columns leave
// Sigma(theta_3) m45 = 0 (6 x 9). With half-angle tangents x4, x5 it is polynomial in the 9
// monomials x4^i x5^j (i, j <= 2); multiplied by x4 as well it is 12 equations in 12
// monomials (i <= 3), and with x3 = tan((theta_3 - delta) / 2) the 12 x 12 matrix is
// A x3^2 + B x3 + C. Its determinant, of degree 24, holds the 16 solutions and 8 spurious
// roots x3 = +-i; the quadratic eigenproblem, as a 24 x 24 companion matrix, gives them all,
// and each eigenvector holds the monomials, hence theta_4 and theta_5. Joints 1 and 2 follow
// from Q's linear system, joint 6 from the rest of the pose, and every candidate is
// polished (ik_newton.cpp). The shift delta keeps theta_3 = pi away from x3 = infinity.
//
// Where the elimination degenerates (Q's non-constant columns dependent, or A singular: arms
// with special geometry, and some poses of them), polynomial() says so. An arm whose probe
// poses degenerate is tried reversed (tool to base: an arm with a1 = 0 becomes one with
// a5 = 0, which the elimination handles); if both fail it gets the 2D search, and so does
// any single pose that degenerates.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {
namespace {

// theta_3 = delta + 2 atan(x3): any fixed value away from the arms' usual pi/2 multiples.
constexpr double kDelta = 0.37;
// Degenerate elimination: the relative size of QR's smallest pivot of Q's 8 columns, or
// the reciprocal condition of A, below this.
constexpr double kDegenerate = 1e-10;
// An eigenvalue whose theta_3 has an imaginary part above this (rad) is no solution; the
// near-real ones (a near-double real root can come out as a close complex pair) seed the
// polish. The spurious roots x3 = +-i have imaginary part 1.
constexpr double kImaginary = 0.02;

// The interpolation nodes of one angle.
constexpr double kNodes[3] = {0.0, 2 * M_PI / 3, 4 * M_PI / 3};

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Vector14d = Eigen::Matrix<double, 14, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

// (s_a s_b, s_a c_b, c_a s_b, c_a c_b, s_a, c_a, s_b, c_b, 1): the products of two joints.
Vector9d products(double ca, double sa, double cb, double sb) {
  Vector9d m;
  m << sa * sb, sa * cb, ca * sb, ca * cb, sa, ca, sb, cb, 1.0;
  return m;
}

// The 14 quantities of (p, l).
Vector14d quantities(const Eigen::Vector3d& p, const Eigen::Vector3d& l) {
  const double pp = p.dot(p), pl = p.dot(l);
  Vector14d f;
  f << p, l, pp, pl, p.cross(l), pp * l - 2 * pl * p;
  return f;
}

// The half-angle form of the 9 products times (1 + x_a^2)(1 + x_b^2): column k holds product
// k's coefficients of x_a^i x_b^j at row 3 i + j (s -> 2x, c -> 1 - x^2, 1 -> 1 + x^2).
Eigen::Matrix<double, 9, 9> half_angle_products() {
  const double s[3] = {0, 2, 0}, c[3] = {1, 0, -1}, one[3] = {1, 0, 1};
  const double* factors[9][2] = {{s, s}, {s, c}, {c, s}, {c, c}, {s, one}, {c, one}, {one, s}, {one, c}, {one, one}};
  Eigen::Matrix<double, 9, 9> H;
  for (int k = 0; k < 9; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H(3 * i + j, k) = factors[k][0][i] * factors[k][1][j];
  return H;
}

// A 6 x 9 block of equations in the monomials x4^i x5^j (i <= 2), and the same times x4,
// as 12 equations in the 12 monomials x4^i x5^j (i <= 3), column 3 i + j.
Matrix12d lift(const Eigen::Matrix<double, 6, 9>& E) {
  Matrix12d M = Matrix12d::Zero();
  M.block<6, 9>(0, 0) = E;
  M.block<6, 9>(6, 3) = E;
  return M;
}

// The ratio x of a monomial vector's entries u_{k+1} / u_k along one power, from the pair
// with the largest entries (the monomials span many orders of magnitude when x is large).
double ratio(const Eigen::Matrix<double, 4, 3>& u, bool along_x4) {
  double best = -1, x = 0;
  const int n = along_x4 ? 3 : 2, m = along_x4 ? 3 : 4;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < m; ++b) {
      const double lo = along_x4 ? u(a, b) : u(b, a), hi = along_x4 ? u(a + 1, b) : u(b, a + 1);
      const double size = std::max(std::abs(lo), std::abs(hi));
      if (size > best) best = size, x = hi / lo;  // lo = 0: x = inf, the angle pi
    }
  return x;
}

}  // namespace

void GeneralIk::prepare_polynomial(bool reversed) {
  // The chain reversed: T06^-1 = Rx(-alpha6) Tx(-a6) Tz(-d6) Rz(-theta6) Rx(-alpha5) ...
  // Rz(-theta1); since Tz commutes with Rz and Tx with Rx, it regroups into standard-DH rows
  // (d, a, alpha) = (-d6, -a5, -alpha5), (-d5, -a4, -alpha4), ..., (-d2, -a1, -alpha1),
  // (-d1, 0, 0) of the joints -theta6 .. -theta1, after the fixed prefix Rx(-alpha6) Tx(-a6).
  poly_.reversed = reversed;
  poly_.rows = rows_;
  poly_.prefix_inverse = Pose::Identity();
  if (reversed) {
    for (int j = 0; j < kDof; ++j) {
      const Row& dz = rows_[size_t(kDof - 1 - j)];
      const Row xa = j < kDof - 1 ? rows_[size_t(kDof - 2 - j)] : Row{0, 0, 1, 0};
      poly_.rows[size_t(j)] = Row{-dz.d, -xa.a, xa.ca, -xa.sa};
    }
    const Row& last = rows_[kDof - 1];
    poly_.prefix_inverse = row_transform(Row{0, last.a, last.ca, last.sa}, 0.0);  // Tx(a6) Rx(alpha6)
  }
  const Rows& r = poly_.rows;
  // P: the left side's 14 quantities at the 27 nodes (theta_3, theta_4, theta_5), and the
  // values of the 27 products there.
  Eigen::Matrix<double, 27, 27> X;
  Eigen::Matrix<double, 27, 14> F;
  int n = 0;
  for (double t3 : kNodes)
    for (double t4 : kNodes)
      for (double t5 : kNodes) {
        const Pose M = row_transform(r[2], t3) * row_transform(r[3], t4) * row_transform(r[4], t5);
        const Vector9d m45 = products(std::cos(t4), std::sin(t4), std::cos(t5), std::sin(t5));
        const double trig3[3] = {1.0, std::sin(t3), std::cos(t3)};
        for (int k = 0; k < 3; ++k) X.block<1, 9>(n, 9 * k) = trig3[k] * m45.transpose();
        F.row(n) = quantities(M.translation(), M.linear().col(2)).transpose();
        ++n;
      }
  const Eigen::Matrix<double, 14, 27> P = X.partialPivLu().solve(F).transpose();
  // With theta_3 = phi + delta: s3 = s_phi cd + c_phi sd, c3 = c_phi cd - s_phi sd.
  const double cd = std::cos(kDelta), sd = std::sin(kDelta);
  const Eigen::Matrix<double, 14, 9> P0 = P.middleCols<9>(0), Ps = P.middleCols<9>(9), Pc = P.middleCols<9>(18);
  const Eigen::Matrix<double, 14, 9> Ps_phi = Ps * cd - Pc * sd, Pc_phi = Ps * sd + Pc * cd;
  const Eigen::Matrix<double, 9, 9> H = half_angle_products();
  // (1 + x3^2) Sigma = (S0 + Sc) + 2 x3 Ss + x3^2 (S0 - Sc), each in the monomials of x4, x5.
  poly_.left = P;
  poly_.a = (P0 - Pc_phi) * H.transpose();
  poly_.b = 2 * Ps_phi * H.transpose();
  poly_.c = (P0 + Pc_phi) * H.transpose();
  poly_.constant_monomials = H.col(8);
  // Q's interpolation: the 9 products of joints 1 and 2 at the 3 x 3 nodes, inverted once.
  Eigen::Matrix<double, 9, 9> Y;
  n = 0;
  for (double t1 : kNodes)
    for (double t2 : kNodes) {
      Y.row(n++) = products(std::cos(t1), std::sin(t1), std::cos(t2), std::sin(t2)).transpose();
    }
  poly_.right_interpolation = Y.inverse();
  for (int k = 0; k < 3; ++k) {
    poly_.inverse_a1[k] = row_transform(r[0], kNodes[k]).inverse();
    poly_.inverse_a2[k] = row_transform(r[1], kNodes[k]).inverse();
  }
}

bool GeneralIk::polynomial(const Pose& target, const Pose& pose06, GeneralSolutions& out) const {
  const Rows& r = poly_.rows;
  // The pose of the chain eliminated (its frame 6 in its frame 0).
  const Pose T06 = poly_.reversed ? Pose(poly_.prefix_inverse * pose06.inverse()) : pose06;
  // M = T06 Rx(-alpha6) Tx(-a6) Tz(-d6): its z axis and origin are those of T06 A6^-1.
  const Pose M = T06 * row_transform(r[5], 0.0).inverse();
  const Eigen::Vector3d l_world = M.linear().col(2), p_world = M.translation();
  // Q by interpolation over the nodes of joints 1 and 2.
  Eigen::Matrix<double, 9, 14> G;
  int n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Pose B = poly_.inverse_a2[j] * poly_.inverse_a1[i];
      G.row(n++) = quantities(B * p_world, B.linear() * l_world).transpose();
    }
  const Eigen::Matrix<double, 14, 9> Q = (poly_.right_interpolation * G).transpose();
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 14, 8>> qr(Q.leftCols<8>());
  const auto& R = qr.matrixR();
  if (!(std::abs(R(7, 7)) > kDegenerate * std::abs(R(0, 0)))) return false;
  const Eigen::Matrix<double, 14, 14> basis = qr.householderQ();
  const Eigen::Matrix<double, 6, 14> N = basis.rightCols<6>().transpose();
  // Sigma = N (P - q0 e_const^T): the constant column of Q moves to the left side's
  // constant product, which is in the theta_3-free block only.
  const Eigen::Matrix<double, 6, 1> Nq0 = N * Q.col(8);
  const Eigen::Matrix<double, 6, 9> shift = Nq0 * poly_.constant_monomials.transpose();
  const Matrix12d A = lift(N * poly_.a - shift), B = lift(N * poly_.b), C = lift(N * poly_.c - shift);
  const Eigen::PartialPivLU<Matrix12d> lu(A);
  if (!(lu.rcond() > kDegenerate)) return false;
  Eigen::Matrix<double, 24, 24> companion;
  companion.topLeftCorner<12, 12>().setZero();
  companion.topRightCorner<12, 12>().setIdentity();
  companion.bottomLeftCorner<12, 12>() = -lu.solve(C);
  companion.bottomRightCorner<12, 12>() = -lu.solve(B);
  // Eigenvalues only (the Schur vectors and eigenvectors would double the cost); each root's
  // monomials are then the null vector of the 12 x 12 matrix there.
  const Eigen::EigenSolver<Eigen::Matrix<double, 24, 24>> eig(companion, false);
  if (eig.info() != Eigen::Success) return false;
  const auto& values = eig.eigenvalues();
  for (int k = 0; k < 24; ++k) {
    const std::complex<double> x = values[k];
    // d theta = 2 dx / (1 + x^2): the imaginary part in theta_3.
    if (std::abs(x.imag()) * 2 / (1 + std::norm(x)) > kImaginary) continue;
    // A conjugate pair kept as near-real gives one seed.
    if (x.imag() < 0) continue;
    const double xr = x.real();
    // M v = 0: v is orthogonal to M's rows, the last column of the QR factors of M^T.
    const Matrix12d Mt = (A * (xr * xr) + B * xr + C).transpose();
    const Eigen::ColPivHouseholderQR<Matrix12d> null_qr(Mt);
    const Vector12d v = null_qr.householderQ() * Vector12d::Unit(11);
    Eigen::Matrix<double, 4, 3> u;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) u(i, j) = v[3 * i + j];
    Thetas t;
    t[2] = kDelta + 2 * std::atan(xr);
    t[3] = 2 * std::atan(ratio(u, true));
    t[4] = 2 * std::atan(ratio(u, false));
    // Joints 1 and 2: Q's non-constant columns times their products = left side - q0.
    const double trig3[3] = {1.0, std::sin(t[2]), std::cos(t[2])};
    const Vector9d m45 = products(std::cos(t[3]), std::sin(t[3]), std::cos(t[4]), std::sin(t[4]));
    Vector14d f = -Q.col(8);
    for (int b = 0; b < 3; ++b) f += trig3[b] * (poly_.left.middleCols<9>(9 * b) * m45);
    const Eigen::Matrix<double, 8, 1> m12 = qr.solve(f);
    t[0] = std::atan2(m12[4], m12[5]);
    t[1] = std::atan2(m12[6], m12[7]);
    // Joint 6: A6 = (A1 .. A5)^-1 T06, whose x axis is (c6, s6, 0).
    Pose T05 = Pose::Identity();
    for (int i = 0; i < 5; ++i) T05 = T05 * row_transform(r[size_t(i)], t[size_t(i)]);
    const Eigen::Matrix3d R6 = T05.linear().transpose() * T06.linear();
    t[5] = std::atan2(R6(1, 0), R6(0, 0));
    if (poly_.reversed) {
      const Thetas u = t;
      for (int i = 0; i < kDof; ++i) t[size_t(i)] = -u[size_t(kDof - 1 - i)];
    }
    accept(target, t, 30, out);
  }
  return true;
}

}  // namespace weldcpp::ik_general
