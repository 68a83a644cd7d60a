// Closed-form IK of spherical-wrist 6R arms (PUMA-like; Khalil & Dombre's decoupling):
// the wrist centre fixes joints 1-3, the wrist orientation joints 4-6.
#include <cmath>

#include "ik_common.hpp"
#include "weldcpp/ik.hpp"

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
  const double rxy = std::hypot(pw.x(), pw.y());
  const double scale = std::max({rxy, std::abs(Z), r[1].a});
  const double rho_abs = sqrt_diff_squares(rxy, std::abs(Z), scale);
  if (std::isnan(rho_abs)) return;
  const bool shoulder_singular = rho_abs < kSnapTol * scale;
  const double L = std::hypot(r[2].a, r[3].d);
  const double phi = std::atan2(-s3 * r[3].d, r[2].a);

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double rho = shoulder ? -rho_abs : rho_abs;
    // On axis 1 itself (rxy = Z = 0) joint 1 is free: atan2(0, 0) = 0 keeps it at 0.
    const double t1 = std::atan2(pw.y(), pw.x()) - std::atan2(-s1 * Z, rho);
    const double X = rho - r[0].a;
    for (int elbow = 0; elbow < 2; ++elbow) {
      double t2, beta;
      bool elbow_singular;
      if (!planar_2r(X, Y, r[1].a, L, elbow ? -1 : 1, t2, beta, elbow_singular)) continue;
      const double t3 = beta - phi;
      const Eigen::Matrix3d R03 = (dh_transform(r[0], t1) * dh_transform(r[1], t2) * dh_transform(r[2], t3)).linear();
      // W = R36 Rx(-alpha6) = Rz(t4) Rx(alpha4) Rz(t5) Rx(alpha5) Rz(t6); its z column is
      // (s5' sin t5 cos t4, s5' sin t5 sin t4, -s4 s5' cos t5) with s4, s5' = sin alpha4, alpha5.
      const Eigen::Matrix3d W =
          R03.transpose() * T06.linear() * Eigen::AngleAxisd(-r[5].alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const double c5 = -s4 * s5 * W(2, 2);
      const double sin5_abs = std::hypot(W(0, 2), W(1, 2));
      for (int wrist = 0; wrist < 2; ++wrist) {
        const double sin5 = wrist ? -sin5_abs : sin5_abs;
        const double t5 = std::atan2(sin5, c5);
        const bool wrist_singular = sin5_abs < kWristTol;
        // Wrist singularity: joint 4 keeps 0 and joint 6 takes the whole rotation.
        const double t4 = wrist_singular ? 0.0 : std::atan2(s5 * sin5 * W(1, 2), s5 * sin5 * W(0, 2));
        const Eigen::Matrix3d A = (Eigen::AngleAxisd(t4, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r[3].alpha, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(t5, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r[4].alpha, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
        const Eigen::Matrix3d R6 = A.transpose() * W;  // = Rz(t6)
        const double t6 = std::atan2(R6(1, 0), R6(0, 0));
        const double theta[6] = {t1, t2, t3, t4, t5, t6};
        add(out, theta, PostureLabel(shoulder | elbow << 1 | wrist << 2),
            shoulder_singular || elbow_singular || wrist_singular);
      }
    }
  }
}

}  // namespace weldcpp
