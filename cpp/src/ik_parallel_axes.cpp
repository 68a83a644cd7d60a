// Closed-form IK of 6R arms with three parallel axes (UR-like; Hawkins 2013), written for
// general standard-DH parameters of the family (alpha signs, a_1, d_2, d_3 read from the
// URDF): joint 1 from the z_1 offset of o_5, joint 5 from z_1 . z_5, joint 6 from z_1 in
// the tool frame, then joints 2-4 as a planar 3R arm.
#include <cmath>

#include "ik_common.hpp"
#include "weldcpp/ik.hpp"

namespace weldcpp {

using namespace ik_detail;

namespace {

// At the wrist singularity (axes 2, 3, 4 and 6 parallel) joint 6 has a one-parameter
// family of solutions: turning it moves o_4 on a circle of radius d_5 around o_5 in the
// arm's plane. Pick the joint-6 angle that puts o_4 at the planar arm's mid reach
// (distance max(a2, a3) from joint 2), or as close to it as the circle allows, so that
// the pose stays reachable whenever some joint-6 angle makes it so.
template <class Planar>
double singular_wrist_joint6(const Planar& planar, double a2, double a3) {
  const Eigen::Vector2d p0 = planar(0.0).translation().template head<2>();
  const Eigen::Vector2d p90 = planar(M_PI / 2).translation().template head<2>();
  const Eigen::Vector2d p180 = planar(M_PI).translation().template head<2>();
  const Eigen::Vector2d c = (p0 + p180) / 2, v0 = p0 - c, v90 = p90 - c;
  const double radius = v0.norm(), dc = c.norm();
  if (radius < 1e-12 || dc < 1e-12) return 0.0;
  const double turn = v0.x() * v90.y() - v0.y() * v90.x() >= 0 ? 1.0 : -1.0;
  const double target = std::clamp(std::max(a2, a3), std::abs(dc - radius), dc + radius);
  const double cos_rel = std::clamp((target * target - dc * dc - radius * radius) / (2 * dc * radius), -1.0, 1.0);
  const double phi = std::atan2(c.y(), c.x()) - std::atan2(v0.y(), v0.x()) + std::acos(cos_rel);
  return turn * phi;
}

}  // namespace

void IkSolver::solve_parallel_axes(const Pose& T06, IkSolutions& out) const {
  const auto& r = dh_.rows;
  const double s1 = std::sin(r[0].alpha), s4 = std::sin(r[3].alpha);
  // o_5 (where axes 5 and 6 meet) does not move with joint 6.
  const Pose T05_rz = T06 * m6_inverse_;  // = T05 Rz(t6)
  const Eigen::Vector3d p5 = T05_rz.translation();
  const Eigen::Vector3d z5 = T05_rz.linear().col(2);
  // o_5 . z_1 = D (axes 2-4 parallel to z_1, axis 5 normal to it), z_1 = s1 (sin t1, -cos t1, 0):
  // R sin(t1 - psi) = s1 D.
  const double D = r[1].d + r[2].d + r[3].d;
  const double R = std::hypot(p5.x(), p5.y());
  const double scale = std::max({R, std::abs(D), r[1].a});
  const double rho_abs = sqrt_diff_squares(R, std::abs(D), scale);
  if (std::isnan(rho_abs)) return;
  const bool shoulder_singular = rho_abs < kSnapTol * scale;
  const double psi = std::atan2(p5.y(), p5.x());

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double t1 = psi + std::atan2(s1 * D, shoulder ? -rho_abs : rho_abs);
    const Pose T01 = dh_transform(r[0], t1);
    const Eigen::Vector3d x1 = T01.linear().col(0), y1 = T01.linear().col(1), z1 = T01.linear().col(2);
    // z_5 in frame 1: (s5' sin t5 cos t234, s5' sin t5 sin t234, -s4 s5' cos t5).
    const double s5 = std::sin(r[4].alpha);
    const double c5 = -s4 * s5 * z1.dot(z5);
    const double sin5_abs = std::hypot(x1.dot(z5), y1.dot(z5));
    // z_1 seen from T05 Rz(t6): (s4 sin t5 cos t6, -s4 sin t5 sin t6, -s4 s5' cos t5).
    const Eigen::Vector3d v = T05_rz.linear().transpose() * z1;
    for (int wrist = 0; wrist < 2; ++wrist) {
      const double sin5 = wrist ? -sin5_abs : sin5_abs;
      const double t5 = std::atan2(sin5, c5);
      const bool wrist_singular = sin5_abs < kWristTol;
      // T14 = T01^-1 T05 T45^-1; removing Rx(alpha4) Tz(d4) leaves Rz(t234) and the 2R point.
      auto planar = [&](double t6) {
        const Pose T05 = T05_rz * Eigen::AngleAxisd(-t6, Eigen::Vector3d::UnitZ());
        return Pose(T01.inverse() * T05 * dh_transform(r[4], t5).inverse() *
                    Eigen::AngleAxisd(-r[3].alpha, Eigen::Vector3d::UnitX()) * Eigen::Translation3d(0, 0, -r[3].d));
      };
      const double t6 = wrist_singular ? singular_wrist_joint6(planar, r[1].a, r[2].a)
                                       : std::atan2(-v.y() * s4 * sin5, v.x() * s4 * sin5);
      const Pose T14 = planar(t6);
      const double t234 = std::atan2(T14.linear()(1, 0), T14.linear()(0, 0));
      for (int elbow = 0; elbow < 2; ++elbow) {
        double t2, t3;
        bool elbow_singular;
        if (!planar_2r(T14.translation().x(), T14.translation().y(), r[1].a, r[2].a, elbow ? -1 : 1, t2, t3,
                       elbow_singular))
          continue;
        const double theta[6] = {t1, t2, t3, t234 - t2 - t3, t5, t6};
        add(out, theta, PostureLabel(shoulder | elbow << 1 | wrist << 2),
            shoulder_singular || elbow_singular || wrist_singular);
      }
    }
  }
}

}  // namespace weldcpp
