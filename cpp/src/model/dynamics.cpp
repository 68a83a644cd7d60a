#include "weldcpp/model/dynamics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace weldcpp {

Vector6d gravity_torques(const Robot& /*robot: d holds its chain*/, RobotData& d, const Vector6d& q,
                         const Eigen::Vector3d& gravity_in_base) {
  check_finite(q);
  if (!gravity_in_base.allFinite()) throw std::invalid_argument("gravity: expected a finite vector");
  if (!d.dyn || d.dyn_gravity != gravity_in_base) {
    d.dyn = std::make_unique<KDL::ChainDynParam>(
        d.arm_chain, KDL::Vector(gravity_in_base.x(), gravity_in_base.y(), gravity_in_base.z()));
    d.dyn_gravity = gravity_in_base;
  }
  d.q.data = q;
  // design.md: JntToGravity returns the holding torque; its return code must be checked.
  const int rc = d.dyn->JntToGravity(d.q, d.tau);
  if (rc < 0) throw std::runtime_error("KDL ChainDynParam::JntToGravity failed with code " + std::to_string(rc));
  return d.tau.data;
}

Vector6d gravity_torques(const Robot& robot, RobotData& d, const Vector6d& q, const Pose& base) {
  // The world's gravity seen from the base: R_base^T g (spec/robots.md "Conventions").
  return gravity_torques(robot, d, q, Eigen::Vector3d(base.linear().transpose() * world_gravity()));
}

Vector6d inverse_dynamics(const Robot& /*robot: d holds its chain*/, RobotData& d, const Vector6d& q,
                          const Vector6d& qd, const Vector6d& qdd, const Eigen::Vector3d& gravity_in_base) {
  check_finite(q);
  check_finite(qd, "qd");
  check_finite(qdd, "qdd");
  if (!gravity_in_base.allFinite()) throw std::invalid_argument("gravity: expected a finite vector");
  if (!d.rne || d.rne_gravity != gravity_in_base) {
    // The same chain and gravity as ChainDynParam's own RNE solver in gravity_torques, so
    // that qd = qdd = 0 gives the same numbers.
    d.rne = std::make_unique<KDL::ChainIdSolver_RNE>(
        d.arm_chain, KDL::Vector(gravity_in_base.x(), gravity_in_base.y(), gravity_in_base.z()));
    d.rne_gravity = gravity_in_base;
  }
  d.q.data = q;
  d.qd.data = qd;
  d.qdd.data = qdd;
  const int rc = d.rne->CartToJnt(d.q, d.qd, d.qdd, d.f_ext, d.tau);
  if (rc < 0) throw std::runtime_error("KDL ChainIdSolver_RNE::CartToJnt failed with code " + std::to_string(rc));
  return d.tau.data;
}

Vector6d inverse_dynamics(const Robot& robot, RobotData& d, const Vector6d& q, const Vector6d& qd,
                          const Vector6d& qdd, const Pose& base) {
  return inverse_dynamics(robot, d, q, qd, qdd, Eigen::Vector3d(base.linear().transpose() * world_gravity()));
}

void joint_accelerations(const std::vector<Vector6d>& q, const std::vector<double>& t, std::vector<Vector6d>& qdd) {
  if (t.size() != q.size())
    throw std::invalid_argument("times: expected " + std::to_string(q.size()) + " values (one per sample), got " +
                                std::to_string(t.size()));
  const long n = long(q.size());
  qdd.assign(q.size(), Vector6d::Constant(std::numeric_limits<double>::quiet_NaN()));
  auto ok = [&](long i) { return i >= 0 && i < n && q[size_t(i)].allFinite(); };
  // The second divided difference (times 2) through samples a < b < c.
  auto second = [&](long a, long b, long c) -> Vector6d {
    const double hm = t[size_t(b)] - t[size_t(a)], hp = t[size_t(c)] - t[size_t(b)];
    return 2.0 * ((q[size_t(c)] - q[size_t(b)]) / hp - (q[size_t(b)] - q[size_t(a)]) / hm) / (hm + hp);
  };
  for (long i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    if (ok(i - 1) && ok(i + 1))
      qdd[size_t(i)] = second(i - 1, i, i + 1);
    else if (ok(i + 1) && ok(i + 2))
      qdd[size_t(i)] = second(i, i + 1, i + 2);
    else if (ok(i - 1) && ok(i - 2))
      qdd[size_t(i)] = second(i - 2, i - 1, i);
    else
      qdd[size_t(i)] = Vector6d::Zero();
  }
}

}  // namespace weldcpp

namespace weldcpp {

Matrix6d gravity_torque_lipschitz(const Robot& robot) {
  // Path lengths along the arm chain from the base frame's origin (header: D(j, k) is the
  // difference of two of them): of each movable joint's axis point and of each body's
  // centre of mass, with the index of the last movable joint before the body (-1: none).
  struct Body {
    int joint;
    double mass, at;
  };
  std::vector<Body> bodies;
  double axis_at[kDof] = {};
  double at = 0.0;  // path length to the current segment's base frame origin
  int joint = -1;
  for (const KDL::Segment& seg : robot.arm_chain().segments) {
    const KDL::Joint& kj = seg.getJoint();
    double to_tip;
    if (kj.getType() == KDL::Joint::Fixed) {
      to_tip = seg.pose(0.0).p.Norm();
    } else {
      // A revolute joint turns its segment about an axis through JointOrigin(), so the tip's
      // distance to that point is the same at every q (the max over a few q only guards
      // against rounding).
      const KDL::Vector o = kj.JointOrigin();
      at += o.Norm();
      axis_at[++joint] = at;
      to_tip = 0.0;
      for (double q = 0.0; q < 6.5; q += 1.0) to_tip = std::max(to_tip, (seg.pose(q).p - o).Norm());
    }
    at += to_tip;
    const KDL::RigidBodyInertia& I = seg.getInertia();
    if (joint >= 0 && I.getMass() > 0.0) bodies.push_back(Body{joint, I.getMass(), at + I.getCOG().Norm()});
  }
  Matrix6d L = Matrix6d::Zero();
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j < kDof; ++j) {
      const int m = std::max(i, j);
      for (const Body& b : bodies)
        if (b.joint >= m) L(i, j) += b.mass * (b.at - axis_at[m]);
    }
  return L;
}

}  // namespace weldcpp
