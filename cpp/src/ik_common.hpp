#pragma once
// Small numerically careful pieces shared by the two closed-form solvers.
#include <algorithm>
#include <cmath>

namespace weldcpp::ik_detail {

// Values that should be >= 0 but come out slightly negative by rounding at the boundary
// of the workspace are clamped; clearly negative ones mean "unreachable".
constexpr double kReachTol = 1e-10;
// Square roots of differences (reach, shoulder offset) carry rounding noise of about
// sqrt(machine epsilon) at a singular pose, so branches closer than this relative value
// are snapped together; the snap moves the solution by a second-order amount only.
constexpr double kSnapTol = 1e-7;
// sin(theta_5) comes from a hypot of matrix entries, accurate to machine precision.
constexpr double kWristTol = 1e-10;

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
// when the two branches coincide (arm stretched or folded).
inline bool planar_2r(double px, double py, double l1, double l2, int sign, double& t1, double& t2,
                      bool& singular) {
  const double D = std::hypot(px, py);
  const double s = l1 + l2;
  // 4 l1^2 l2^2 sin^2 t2 = ((l1 + l2)^2 - D^2) (D^2 - (l1 - l2)^2), each factor from products.
  const double outer = (s - D) * (s + D);
  const double inner = (D - std::abs(l1 - l2)) * (D + std::abs(l1 - l2));
  const double tol = kReachTol * s * s;
  if (outer < -tol || inner < -tol) return false;
  double sin_t2 = sign * std::sqrt(std::max(outer, 0.0) * std::max(inner, 0.0)) / (2 * l1 * l2);
  const double cos_t2 = (D * D - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  singular = std::abs(sin_t2) < kSnapTol;
  if (singular) sin_t2 = 0.0;
  t2 = std::atan2(sin_t2, cos_t2);
  t1 = std::atan2(py, px) - std::atan2(l2 * std::sin(t2), l1 + l2 * std::cos(t2));
  return true;
}

}  // namespace weldcpp::ik_detail
