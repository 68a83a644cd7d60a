// The position subproblem of three revolute joints (ik_general.hpp): A1 A2 A3 w = P.
// Derivation (Pieper's; our standard-DH rows, theta = t):
//   h  = A3(t3) w = Rz(t3) wv,              wv = (a3 + w_x, ca3 w_y - sa3 w_z, d3 + sa3 w_y + ca3 w_z)
//   k  = (a2, 0, d2) + Rx(alpha2) h,        linear in (cos t3, sin t3)
//   g  = Rz(t2) k = (A, B, k3),             A^2 + B^2 = k1^2 + k2^2
//   P  = Rz(t1) ((a1, 0, d1) + Rx(alpha1) g)
// |P|^2 and P_z do not depend on t1:
//   u := |P|^2 - a1^2 - d1^2 - |k|^2 - 2 d1 ca1 k3 - 2 d1 V = 2 a1 A
//   V := P_z - d1 - ca1 k3                                   = sa1 B
// both linear in (cos t3, sin t3), and eliminating A, B:
//   F(t3) = sa1^2 u^2 + 4 a1^2 V^2 - 4 a1^2 sa1^2 (k1^2 + k2^2) = 0,
// a trigonometric polynomial of degree 2 (up to 4 roots). With a1 = 0 it is u = 0, with
// sa1 = 0 it is V = 0: degree 1, two roots by an arc-cosine, and then the sign of a square
// root gives the other of A, B (two more), so each solution has a stable branch label.
#include <cmath>

#include <Eigen/Eigenvalues>

#include "ik/ik_common.hpp"
#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {
namespace {

constexpr double kZero = 1e-12;  // a1 / scale or sa1 below this: the degree-1 case

// f0 + fc cos t + fs sin t.
struct Trig1 {
  double f0 = 0, fc = 0, fs = 0;
  double at(double c, double s) const { return f0 + fc * c + fs * s; }
};

// The terms of the equations at one t3.
struct Terms {
  double k1, k2, k3, u, V;
};

struct Equations {
  const Position3RProblem& pb;
  Eigen::Vector3d wv;
  double P2, Pz;
  Terms at(double c3, double s3) const {
    const Row &r1 = pb.r1, &r2 = pb.r2;
    const double hx = c3 * wv.x() - s3 * wv.y(), hy = s3 * wv.x() + c3 * wv.y(), hz = wv.z();
    Terms e;
    e.k1 = r2.a + hx;
    e.k2 = r2.ca * hy - r2.sa * hz;
    e.k3 = r2.d + r2.sa * hy + r2.ca * hz;
    const double k_sq = e.k1 * e.k1 + e.k2 * e.k2 + e.k3 * e.k3;
    e.V = Pz - r1.d - r1.ca * e.k3;
    e.u = P2 - r1.a * r1.a - r1.d * r1.d - k_sq - 2 * r1.d * r1.ca * e.k3 - 2 * r1.d * e.V;
    return e;
  }
};

// A linear form in (cos t, sin t) from its values at t = 0, pi/2, pi (exact: u and V are
// linear in them, since |h| does not depend on t3).
template <class F>
Trig1 fit(F f) {
  const double f_0 = f(1.0, 0.0), f_half = f(0.0, 1.0), f_pi = f(-1.0, 0.0);
  Trig1 t;
  t.f0 = 0.5 * (f_0 + f_pi);
  t.fc = 0.5 * (f_0 - f_pi);
  t.fs = f_half - t.f0;
  return t;
}

// Roots of f0 + fc cos t + fs sin t = 0: t = phi +- acos(-f0 / r), as cos and sin. Returns
// how many (0 or 2); `fold` when they coincide within rounding (|f0| = r). Beyond
// |f0| = r + tol there is no root: with `clamp` the least-squares one (the argument
// clamped, `clamped` set) is returned twice instead, else none.
int roots_degree1_cs(const Trig1& f, double tol, double (&c)[2], double (&s)[2], bool& fold, bool clamp,
                     bool& clamped, double& excess) {
  const double r = std::sqrt(f.fc * f.fc + f.fs * f.fs);
  fold = false;
  clamped = false;
  excess = 0;
  if (!(r > 0)) return 0;
  double cd = -f.f0 / r;
  if (std::abs(cd) > 1.0) {
    if (std::abs(cd) > 1.0 + tol) {
      if (!clamp) return 0;
      clamped = true;
      excess = std::abs(cd) - 1.0;
    }
    cd = cd > 0 ? 1.0 : -1.0;
  }
  if (std::abs(cd) > 1.0 - tol) fold = true;
  const double sd = std::sqrt(std::max(0.0, 1.0 - cd * cd)), cp = f.fc / r, sp = f.fs / r;
  c[0] = cp * cd - sp * sd, s[0] = sp * cd + cp * sd;  // phi + delta
  c[1] = cp * cd + sp * sd, s[1] = sp * cd - cp * sd;  // phi - delta
  return 2;
}

// The same roots as angles.
int roots_degree1(const Trig1& f, double tol, double (&t)[2], bool& fold, bool clamp, bool& clamped) {
  double c[2], s[2], excess;
  const int n = roots_degree1_cs(f, tol, c, s, fold, clamp, clamped, excess);
  for (int i = 0; i < n; ++i) t[i] = std::atan2(s[i], c[i]);
  return n;
}

// Product of two linear forms as a degree-2 trigonometric polynomial
// (c0, c1c, c1s, c2c, c2s) of (1, cos t, sin t, cos 2t, sin 2t).
using Trig2 = std::array<double, 5>;
Trig2 product(const Trig1& a, const Trig1& b) {
  return {a.f0 * b.f0 + 0.5 * (a.fc * b.fc + a.fs * b.fs), a.f0 * b.fc + a.fc * b.f0, a.f0 * b.fs + a.fs * b.f0,
          0.5 * (a.fc * b.fc - a.fs * b.fs), 0.5 * (a.fc * b.fs + a.fs * b.fc)};
}

double eval2(const Trig2& f, double t) {
  return f[0] + f[1] * std::cos(t) + f[2] * std::sin(t) + f[3] * std::cos(2 * t) + f[4] * std::sin(2 * t);
}
double derivative2(const Trig2& f, double t) {
  return -f[1] * std::sin(t) + f[2] * std::cos(t) - 2 * f[3] * std::sin(2 * t) + 2 * f[4] * std::cos(2 * t);
}

// Real roots of a degree-2 trigonometric polynomial: the roots on the unit circle of
// z^2 F(z) (z = e^{it}), a complex quartic, from its companion matrix's eigenvalues
// (fixed size: no allocation), then a few Newton steps on F. Near-tangent pairs of roots
// come out slightly off the circle; they are kept within a loose band and polished.
int roots_degree2(const Trig2& f, double (&t)[4]) {
  using C = std::complex<double>;
  const C c4(0.5 * f[3], -0.5 * f[4]), c3(0.5 * f[1], -0.5 * f[2]), c2(f[0], 0.0);
  const C c1 = std::conj(c3), c0 = std::conj(c4);
  const double big = std::max({std::abs(c4), std::abs(c3), std::abs(c2)});
  if (!(big > 0)) return 0;
  int n = 0;
  if (std::abs(c4) < 1e-13 * big) {  // degree 1 after all
    double r[2];
    bool fold, clamped;
    const int m = roots_degree1(Trig1{f[0], f[1], f[2]}, 1e-9, r, fold, false, clamped);
    for (int i = 0; i < m; ++i) t[n++] = r[i];
    return n;
  }
  Eigen::Matrix<C, 4, 4> companion = Eigen::Matrix<C, 4, 4>::Zero();
  const C lead = c4;
  companion(0, 0) = -c3 / lead;
  companion(0, 1) = -c2 / lead;
  companion(0, 2) = -c1 / lead;
  companion(0, 3) = -c0 / lead;
  companion(1, 0) = companion(2, 1) = companion(3, 2) = C(1.0, 0.0);
  Eigen::ComplexEigenSolver<Eigen::Matrix<C, 4, 4>> es(companion, false);
  if (es.info() != Eigen::Success) return 0;
  for (int i = 0; i < 4; ++i) {
    const C z = es.eigenvalues()[i];
    if (std::abs(std::abs(z) - 1.0) > 0.3) continue;
    double x = std::arg(z);
    for (int it = 0; it < 4; ++it) {
      const double d = derivative2(f, x);
      if (!(std::abs(d) > 0)) break;
      const double step = eval2(f, x) / d;
      if (std::abs(step) > 0.1) break;
      x -= step;
    }
    bool dup = false;
    for (int k = 0; k < n; ++k) dup |= std::abs(std::remainder(t[k] - x, 2 * M_PI)) < 1e-9;
    if (!dup) t[n++] = x;
  }
  return n;
}

}  // namespace

bool Position3RProblem::linear() const { return std::abs(r1.a) < kZero * scale || std::abs(r1.sa) < kZero; }

int solve_position_3r(const Position3RProblem& pb, const Eigen::Vector3d& w, const Eigen::Vector3d& P,
                      Position3R (&out)[4], int only) {
  const Row &r1 = pb.r1, &r3 = pb.r3;
  const Equations eq{pb,
                     Eigen::Vector3d(r3.a + w.x(), r3.ca * w.y() - r3.sa * w.z(), r3.d + r3.sa * w.y() + r3.ca * w.z()),
                     P.squaredNorm(), P.z()};
  const double scale2 = pb.scale * pb.scale;
  int n = 0;
  // Sets cos and sin of an angle from an unnormalised (x, y); (1, 0) for the zero vector
  // (an axis-1 singularity: joint 1 free, kept at 0).
  auto set = [](Position3R& s, int i, double x, double y) {
    const double r = std::sqrt(x * x + y * y);
    if (r > 0) {
      const double inv = 1.0 / r;  // one division, not two: the search calls this 8 times a sample
      s.c[i] = x * inv, s.s[i] = y * inv;
    } else {
      s.c[i] = 1, s.s[i] = 0;
    }
  };
  // t2 and t1 once t3 and (A, B) are known.
  auto finish = [&](double c3, double s3, double A, double B, const Terms& e, int branch, bool fold, double excess) {
    Position3R& s = out[n];
    s.c[2] = c3, s.s[2] = s3;
    // (A, B) = Rz(t2) (k1, k2).
    set(s, 1, A * e.k1 + B * e.k2, B * e.k1 - A * e.k2);
    // P = Rz(t1) m, m = (a1 + A, ca1 B - sa1 k3, d1 + sa1 B + ca1 k3).
    const double mx = r1.a + A, my = r1.ca * B - r1.sa * e.k3;
    set(s, 0, P.x() * mx + P.y() * my, P.y() * mx - P.x() * my);
    s.branch = branch;
    s.fold = fold;
    s.clamped = excess > 0;
    s.excess = excess;
    ++n;
  };
  if (pb.linear()) {
    const bool a_zero = std::abs(r1.a) < kZero * pb.scale;
    // a1 = 0: u(t3) = 0, B = V / sa1, A = +-sqrt(k1^2 + k2^2 - B^2); sa1 = 0: V(t3) = 0,
    // A = u / (2 a1), B = +-sqrt(k1^2 + k2^2 - A^2).
    const Trig1 f = a_zero ? fit([&](double c, double s) { return eq.at(c, s).u; })
                           : fit([&](double c, double s) { return eq.at(c, s).V; });
    double rc[2], rs[2], excess3;
    bool fold3, clamped3;
    const int m = roots_degree1_cs(f, 1e-12, rc, rs, fold3, pb.least_squares, clamped3, excess3);
    for (int i = 0; i < m; ++i) {
      if (only >= 0 && i != (only & 1)) continue;
      const Terms e = eq.at(rc[i], rs[i]);
      const double known = a_zero ? e.V / r1.sa : e.u / (2 * r1.a);
      const double rest = e.k1 * e.k1 + e.k2 * e.k2 - known * known;
      const bool short_of = rest < -1e-10 * scale2;
      if (short_of && !pb.least_squares) continue;
      const double root = std::sqrt(std::max(rest, 0.0));
      const bool fold = fold3 || root < 1e-7 * pb.scale;
      const double excess = std::max(excess3, short_of ? -rest / scale2 : 0.0);
      for (int sign = 0; sign < 2; ++sign) {
        if (only >= 0 && sign != (only >> 1)) continue;
        const double other = sign ? -root : root;
        if (a_zero)
          finish(rc[i], rs[i], other, known, e, i | (sign << 1), fold, excess);
        else
          finish(rc[i], rs[i], known, other, e, i | (sign << 1), fold, excess);
      }
    }
    return n;
  }
  // The general case: F(t3) from the linear forms of u, V, k1, k2.
  const Trig1 u = fit([&](double c, double s) { return eq.at(c, s).u; });
  const Trig1 V = fit([&](double c, double s) { return eq.at(c, s).V; });
  const Trig1 k1 = fit([&](double c, double s) { return eq.at(c, s).k1; });
  const Trig1 k2 = fit([&](double c, double s) { return eq.at(c, s).k2; });
  const Trig2 uu = product(u, u), VV = product(V, V), k11 = product(k1, k1), k22 = product(k2, k2);
  const double wu = r1.sa * r1.sa, wV = 4 * r1.a * r1.a, wk = 4 * r1.a * r1.a * r1.sa * r1.sa;
  Trig2 F;
  for (int i = 0; i < 5; ++i) F[size_t(i)] = wu * uu[size_t(i)] + wV * VV[size_t(i)] - wk * (k11[size_t(i)] + k22[size_t(i)]);
  double roots[4];
  const int m = roots_degree2(F, roots);
  for (int i = 0; i < m; ++i) {
    const double c3 = std::cos(roots[i]), s3 = std::sin(roots[i]);
    const Terms e = eq.at(c3, s3);
    finish(c3, s3, e.u / (2 * r1.a), e.V / r1.sa, e, i, false, 0.0);
  }
  return n;
}

}  // namespace weldcpp::ik_general
