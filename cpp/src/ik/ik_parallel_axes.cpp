// Closed-form IK of 6R arms with three parallel axes (UR-like; Hawkins 2013), written for
// general standard-DH parameters of the family (alpha signs, a_1, d_2, d_3 read from the
// URDF): joint 1 from the z_1 offset of o_5, joint 5 from z_1 . z_5, joint 6 from z_1 in
// the tool frame, then joints 2-4 as a planar 3R arm.
#include <cmath>

#include "ik/ik_common.hpp"
#include "weldcpp/ik/ik.hpp"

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
  const double R = norm2(p5.x(), p5.y());
  const double scale = std::max({R, std::abs(D), r[1].a});
  const double rho_abs = sqrt_diff_squares(R, std::abs(D), scale);
  if (std::isnan(rho_abs)) return;
  const bool shoulder_singular = rho_abs < kSnapTol * scale;

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    // t1 = psi + atan2(s1 D, +-rho), psi = atan2(p5y, p5x), as one atan2.
    const double rho = shoulder ? -rho_abs : rho_abs;
    const Direction d1 = direction(p5.x() * rho - p5.y() * s1 * D, p5.y() * rho + p5.x() * s1 * D);
    // T01^-1 T05 Rz(t6) = M1^-1 Rz(-t1) T05 Rz(t6).
    const Pose P = m1_inverse_ * rot_z(d1.c, -d1.s) * T05_rz;
    const Eigen::Matrix3d R01 = rot_z(d1.c, d1.s).linear() * m1_inverse_.linear().transpose();
    const Eigen::Vector3d x1 = R01.col(0), y1 = R01.col(1), z1 = R01.col(2);
    // z_5 in frame 1: (s5' sin t5 cos t234, s5' sin t5 sin t234, -s4 s5' cos t5).
    const double s5 = std::sin(r[4].alpha);
    const double c5 = -s4 * s5 * z1.dot(z5);
    const double sin5_abs = norm2(x1.dot(z5), y1.dot(z5));
    const bool wrist_singular = sin5_abs < kWristTol;
    // z_1 seen from T05 Rz(t6): (s4 sin t5 cos t6, -s4 sin t5 sin t6, -s4 s5' cos t5).
    const Eigen::Vector3d v = T05_rz.linear().transpose() * z1;
    for (int wrist = 0; wrist < (wrist_singular ? 1 : 2); ++wrist) {
      const double sin5 = wrist ? -sin5_abs : sin5_abs;
      const Direction d5 = direction(c5, sin5);
      const Pose tail = m5_inverse_ * rot_z(d5.c, -d5.s) * undo_row4_;  // (Rz(t5) M5)^-1 Rx(-alpha4) Tz(-d4)
      // T14 = T01^-1 T05 T45^-1 with Rx(alpha4) Tz(d4) removed: Rz(t234) and the 2R point.
      auto planar = [&](double t6) { return Pose(P * rot_z(-t6) * tail); };
      Direction d6;
      if (wrist_singular) {
        d6.angle = singular_wrist_joint6(planar, r[1].a, r[2].a);
        d6.c = std::cos(d6.angle);
        d6.s = std::sin(d6.angle);
      } else {
        d6 = direction(v.x() * s4 * sin5, -v.y() * s4 * sin5);
      }
      const Pose T14 = P * rot_z(d6.c, -d6.s) * tail;
      const double t234 = std::atan2(T14.linear()(1, 0), T14.linear()(0, 0));
      for (int elbow = 0; elbow < 2; ++elbow) {
        Planar2R arm;
        if (!planar_2r(T14.translation().x(), T14.translation().y(), r[1].a, r[2].a, elbow ? -1 : 1, arm)) continue;
        const double theta[6] = {d1.angle, arm.t1, arm.t2, t234 - arm.t1 - arm.t2, d5.angle, d6.angle};
        add(out, theta, PostureLabel(shoulder | elbow << 1 | wrist << 2),
            shoulder_singular || arm.singular || wrist_singular);
      }
    }
  }
}

}  // namespace weldcpp
