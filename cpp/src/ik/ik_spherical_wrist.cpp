// Closed-form IK of spherical-wrist 6R arms (PUMA-like; Khalil & Dombre's decoupling):
// the wrist centre fixes joints 1-3, the wrist orientation joints 4-6.
#include <cmath>

#include "ik/ik_common.hpp"
#include "weldcpp/ik/ik.hpp"

namespace weldcpp {

using namespace ik_detail;

void IkSolver::solve_spherical_wrist(const Pose& T06, IkSolutions& out) const {
  const auto& r = dh_.rows;
  const double s1 = std::sin(r[0].alpha), s3 = std::sin(r[2].alpha);
  const double s4 = std::sin(r[3].alpha), s5 = std::sin(r[4].alpha);
  // The wrist centre o_4 = o_5 does not move with joint 6: o_5 = T06 M6^-1 0.
  const Eigen::Vector3d pw = (T06 * m6_inverse_).translation();
  // In frame 1 the wrist centre is (X, Y, Z) with Z = d2 + d3 fixed and (X, Y) a planar
  // 2R arm of links a2 and L = |(a3, -s3 d4)|; in frame 0, pw = Rz(t1) (a1 + X, -s1 Z, d1 + s1 Y).
  const double Z = r[1].d + r[2].d;
  const double Y = s1 * (pw.z() - r[0].d);
  const double rxy = norm2(pw.x(), pw.y());
  const double scale = std::max({rxy, std::abs(Z), r[1].a});
  const double rho_abs = sqrt_diff_squares(rxy, std::abs(Z), scale);
  if (std::isnan(rho_abs)) return;
  const bool shoulder_singular = rho_abs < kSnapTol * scale;
  const double L = norm2(r[2].a, r[3].d);
  const double phi = std::atan2(-s3 * r[3].d, r[2].a), cphi = r[2].a / L, sphi = -s3 * r[3].d / L;

  // W = R03^T R06 Rx(-alpha6) = Rz(t4) Rx(alpha4) Rz(t5) Rx(alpha5) Rz(t6).
  const Eigen::Matrix3d R06 = T06.linear() * rx_minus_alpha6_;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double rho = shoulder ? -rho_abs : rho_abs;
    // t1 = atan2(py, px) - atan2(-s1 Z, rho); on axis 1 itself (rxy = Z = 0) joint 1 is
    // free and direction() keeps it at 0.
    const Direction d1 = direction(pw.x() * rho - pw.y() * s1 * Z, pw.y() * rho + pw.x() * s1 * Z);
    const double X = rho - r[0].a;
    // R01 = Rz(t1) Rx(alpha1) with alpha1 = +-pi/2.
    Eigen::Matrix3d R01;
    R01 << d1.c, 0, d1.s * s1, d1.s, 0, -d1.c * s1, 0, s1, 0;
    const Eigen::Matrix3d R16 = R01.transpose() * R06;
    for (int elbow = 0; elbow < 2; ++elbow) {
      Planar2R arm;
      if (!planar_2r(X, Y, r[1].a, L, elbow ? -1 : 1, arm)) continue;
      const double t2 = arm.t1, t3 = arm.t2 - phi;
      // R13 = Rz(t2 + t3) Rx(alpha3) (alpha2 = 0, alpha3 = +-pi/2), t2 + t3 = arm angles - phi.
      const double cs = arm.c1 * arm.c2 - arm.s1 * arm.s2, ss = arm.s1 * arm.c2 + arm.c1 * arm.s2;
      const double c23 = cs * cphi + ss * sphi, s23 = ss * cphi - cs * sphi;
      Eigen::Matrix3d R13;
      R13 << c23, 0, s23 * s3, s23, 0, -c23 * s3, 0, s3, 0;
      const Eigen::Matrix3d W = R13.transpose() * R16;
      // W's z column is (s5' sin t5 cos t4, s5' sin t5 sin t4, -s4 s5' cos t5) and its last
      // row (s4 sin t5 cos t6, -s4 sin t5 sin t6, -s4 s5' cos t5), s4, s5' = sin alpha4, alpha5.
      const double c5 = -s4 * s5 * W(2, 2);
      const double sin5_abs = norm2(W(0, 2), W(1, 2));
      const bool wrist_singular = sin5_abs < kWristTol;
      const bool singular = shoulder_singular || arm.singular || wrist_singular;
      const PostureLabel label = PostureLabel(shoulder | elbow << 1);
      if (sin5_abs > kNearWrist) {
        const double t4 = std::atan2(s5 * W(1, 2), s5 * W(0, 2));
        const double t5 = std::atan2(sin5_abs, c5);
        const double t6 = std::atan2(-s4 * W(2, 1), s4 * W(2, 0));
        const double theta[6] = {d1.angle, t2, t3, t4, t5, t6};
        add(out, theta, label, singular);
        // The wrist flip: (t4 + pi, -t5, t6 + pi) gives the same W.
        const double flip[6] = {d1.angle, t2, t3, t4 + M_PI, -t5, t6 + M_PI};
        add(out, flip, PostureLabel(label | 4), singular);
        continue;
      }
      for (int wrist = 0; wrist < (wrist_singular ? 1 : 2); ++wrist) {
        // At (or near) the wrist singularity joint 4 keeps 0 (or its ill-conditioned value)
        // and joint 6 takes the rest of the rotation, Rz(t6) = (Rz(t4) Rx(alpha4) Rz(t5)
        // Rx(alpha5))^T W, so that errors in t4 cancel.
        const double sin5 = wrist ? -sin5_abs : sin5_abs;
        const double t5 = std::atan2(sin5, c5);
        const double t4 = wrist_singular ? 0.0 : std::atan2(s5 * sin5 * W(1, 2), s5 * sin5 * W(0, 2));
        const Eigen::Matrix3d A = (Eigen::AngleAxisd(t4, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r[3].alpha, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(t5, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r[4].alpha, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        const Eigen::Matrix3d R6 = A.transpose() * W;
        const double theta[6] = {d1.angle, t2, t3, t4, t5, std::atan2(R6(1, 0), R6(0, 0))};
        add(out, theta, PostureLabel(label | wrist << 2), singular);
      }
    }
  }
}

}  // namespace weldcpp
