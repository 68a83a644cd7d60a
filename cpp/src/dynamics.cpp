#include "weldcpp/dynamics.hpp"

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

}  // namespace weldcpp
