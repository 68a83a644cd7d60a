#pragma once
// Static joint torques (spec/robots.md "Masses": gravity only, dynamic torques neglected).
#include "weldcpp/kinematics.hpp"

namespace weldcpp {

// spec/robots.md "Conventions": gravity is (0, 0, -9.81) m/s^2 in the world frame.
inline Eigen::Vector3d world_gravity() { return Eigen::Vector3d(0.0, 0.0, -9.81); }

// The torque each motor applies to hold the arm still at q, in N·m, with `gravity_in_base`
// the gravity vector expressed in the robot's base frame.
Vector6d gravity_torques(const Robot& robot, RobotData& data, const Vector6d& q,
                         const Eigen::Vector3d& gravity_in_base);

// Same, for a base placed at `base` in the world (floor, wall, ceiling mounts).
Vector6d gravity_torques(const Robot& robot, RobotData& data, const Vector6d& q, const Pose& base);

}  // namespace weldcpp
