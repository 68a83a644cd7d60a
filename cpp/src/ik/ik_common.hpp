#pragma once
// Small numerically careful pieces shared by the two closed-form solvers.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace weldcpp::ik_detail {

// |(x, y)| for the solver's metre- and unit-sized values: std::hypot's overflow care costs
// more than the rest of a solve step, and nothing here comes near overflow.
inline double norm2(double x, double y) { return std::sqrt(x * x + y * y); }

// Values that should be >= 0 but come out slightly negative by rounding at the boundary
// of the workspace are clamped; clearly negative ones mean "unreachable".
constexpr double kReachTol = 1e-10;
// Square roots of differences (reach, shoulder offset) carry rounding noise of about
// sqrt(machine epsilon) at a singular pose, so branches closer than this relative value
// are snapped together; the snap moves the solution by a second-order amount only.
constexpr double kSnapTol = 1e-7;
// sin(theta_5) comes from a hypot of matrix entries, accurate to machine precision.
constexpr double kWristTol = 1e-10;
// Below this |sin(theta_5)| joints 4 and 6 are ill-conditioned separately: the last one is
// solved from the remaining rotation so that their errors cancel.
constexpr double kNearWrist = 1e-4;

// sqrt(x*x - y*y) as sqrt((x - y)(x + y)) for x, y >= 0, or NaN when clearly unreachable;
// snapped to 0 within kSnapTol * scale. With y = 0 there is no rounding noise to remove
// (and snapping would move the solution by a first-order amount), so x is returned as is.
inline double sqrt_diff_squares(double x, double y, double scale) {
  const double v = (x - y) * (x + y);
  if (v < -kReachTol * scale * scale) return std::nan("");
  const double r = std::sqrt(std::max(v, 0.0));
  return r < kSnapTol * scale && y > kSnapTol * scale ? 0.0 : r;
}

// A planar 2R arm: (px, py) = l1 u(t1) + l2 u(t1 + t2). `sign` picks the elbow branch
// (sin t2 >= 0 for +1). Returns false when the point is out of reach. `singular` is set
// when the two branches coincide (arm stretched or folded). Also gives cos and sin of t1
// and t2 so that callers need no further trigonometry (atan2 dominates the solve time).
struct Planar2R {
  double t1, t2, c1, s1, c2, s2;
  bool singular;
};

inline bool planar_2r(double px, double py, double l1, double l2, int sign, Planar2R& out) {
  const double D2 = px * px + py * py, D = std::sqrt(D2);
  const double s = l1 + l2, dl = std::abs(l1 - l2);
  // 4 l1^2 l2^2 sin^2 t2 = ((l1 + l2)^2 - D^2) (D^2 - (l1 - l2)^2), each factor from products.
  const double outer = (s - D) * (s + D);
  const double inner = (D - dl) * (D + dl);
  const double tol = kReachTol * s * s;
  if (outer < -tol || inner < -tol) return false;
  double sin_t2 = sign * std::sqrt(std::max(outer, 0.0) * std::max(inner, 0.0)) / (2 * l1 * l2);
  double cos_t2 = (D2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  out.singular = std::abs(sin_t2) < kSnapTol;
  if (out.singular) sin_t2 = 0.0;
  const double n2 = norm2(cos_t2, sin_t2);
  out.c2 = cos_t2 / n2;
  out.s2 = sin_t2 / n2;
  out.t2 = std::atan2(out.s2, out.c2);
  // t1 = atan2(py, px) - atan2(k2, k1), as one atan2 of the angle difference.
  const double k1 = l1 + l2 * out.c2, k2 = l2 * out.s2;
  const double y = py * k1 - px * k2, x = px * k1 + py * k2;
  const double n1 = norm2(x, y);
  out.t1 = std::atan2(y, x);
  out.c1 = n1 > 0 ? x / n1 : 1.0;
  out.s1 = n1 > 0 ? y / n1 : 0.0;
  return true;
}

// Wraps an angle to (-pi, pi]; the solvers' angles are sums of a few atan2 values, so a
// couple of steps suffice (cheaper than std::remainder on the hot path).
inline double wrap_angle(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

// A rotation about z as an isometry, from its cosine and sine.
inline Eigen::Isometry3d rot_z(double c, double s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << c, -s, 0, s, c, 0, 0, 0, 1;
  return T;
}
inline Eigen::Isometry3d rot_z(double angle) { return rot_z(std::cos(angle), std::sin(angle)); }

// The angle of (x, y) and its unit vector; (1, 0) for the zero vector.
struct Direction {
  double angle, c, s;
};
inline Direction direction(double x, double y) {
  const double n = norm2(x, y);
  if (!(n > 0)) return {0.0, 1.0, 0.0};
  return {std::atan2(y, x), x / n, y / n};
}

}  // namespace weldcpp::ik_detail
