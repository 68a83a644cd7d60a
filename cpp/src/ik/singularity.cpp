// Distances to the three singular families (spec/robots.md "Singularities"); the
// definitions are documented on SingularityDistances in ik.hpp.
#include <algorithm>
#include <cmath>

#include "ik/ik_general.hpp"
#include "weldcpp/ik/ik.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {
namespace {
constexpr double kDeg = 180.0 / M_PI;
// Distance of an angle to the nearest multiple of pi, in degrees.
double to_multiple_of_pi_deg(double a) { return std::abs(std::remainder(a, M_PI)) * kDeg; }
}  // namespace

SingularityDistances IkSolver::singularity(const Vector6d& q) const {
  // issue 16: a NaN angle made every distance NaN, so that is_singular said false.
  if (!q.allFinite()) require_finite(q.data(), kDof, "q");  // the names built only for an error
  const auto& r = dh_.rows;
  double theta[6];
  for (int i = 0; i < kDof; ++i) theta[i] = q[i] + r[i].offset;
  SingularityDistances s;
  if (family_ == IkFamily::General) {
    // spec/robots.md: the 6-degree margin as an equivalent in the smallest singular value
    // of the geometric Jacobian (SingularityDistances::jacobian_deg). The other families
    // stay at 90, and shoulder_reach_m at 0, so that SingularityMemo never proves a
    // configuration clear from another's distances (the levers are the closed forms').
    ik_general::Thetas t;
    for (int i = 0; i < kDof; ++i) t[size_t(i)] = theta[i];
    const double sigma = general_->smallest_singular_value_at(t);
    s.jacobian_deg = std::min(90.0, std::acos(std::max(-1.0, 1.0 - sigma * sigma)) * kDeg);
    return s;
  }
  s.wrist_deg = to_multiple_of_pi_deg(theta[4]);
  // Elbow: the angle of the second link of the planar 2R arm, from stretched or folded.
  if (family_ == IkFamily::SphericalWrist) {
    s.elbow_deg = to_multiple_of_pi_deg(theta[2] + elbow_phi_);
  } else {
    s.elbow_deg = to_multiple_of_pi_deg(theta[2]);
  }
  // Shoulder: the wrist point (o_4 = o_5 for the spherical wrist, o_5 for parallel axes;
  // both are the origin of DH frame 5) against axis 1, in the arm's plane. (dh_transform's
  // matrix, with the rows' alpha terms precomputed.)
  auto row = [&](int i) {
    Pose A = Pose::Identity();
    const double ct = std::cos(theta[i]), st = std::sin(theta[i]), ca = cos_alpha_[size_t(i)], sa = sin_alpha_[size_t(i)];
    A.matrix() << ct, -st * ca, st * sa, r[i].a * ct, st, ct * ca, -ct * sa, r[i].a * st, 0, sa, ca, r[i].d, 0, 0, 0, 1;
    return A;
  };
  const Pose first = row(0);
  Pose T = Pose::Identity() * first;
  for (int i = 1; i < 5; ++i) T = T * row(i);
  const Eigen::Vector3d p = T.translation();
  const Eigen::Vector3d x1 = first.linear().col(0);
  const double rho = x1.dot(p);  // axis 1 is the z axis of frame 0
  const double h = p.z() - r[0].d;
  s.shoulder_deg = std::atan2(std::abs(rho), std::abs(h)) * kDeg;
  s.shoulder_reach_m = std::hypot(rho, h);
  return s;
}

bool IkSolver::proves_jacobian_clear(const Vector6d& q, double margin_deg) const {
  if (family_ != IkFamily::General || !q.allFinite() || !(margin_deg >= 0.0 && margin_deg <= 90.0)) return false;
  // The relative slack (1e-6) covers the factorisation's rounding against the SVD's: a
  // state within it of the margin is left to singularity(), whose verdict is the rule's.
  const double sigma = std::sqrt(1.0 - std::cos(margin_deg / kDeg)) * (1.0 + 1e-6);
  ik_general::Thetas t;
  for (int i = 0; i < kDof; ++i) t[size_t(i)] = q[i] + dh_.rows[size_t(i)].offset;
  return general_->smallest_singular_value_above(t, sigma);
}

bool IkSolver::is_singular(const Vector6d& q, double margin_deg) const {
  // A NaN margin compares false: the rule would be off (issue 16).
  if (!(margin_deg >= 0.0 && margin_deg <= 90.0))
    require_range(margin_deg, "margin_deg", 0.0, 90.0, "an angle in degrees");
  return singularity(q).min() < margin_deg;
}

}  // namespace weldcpp
