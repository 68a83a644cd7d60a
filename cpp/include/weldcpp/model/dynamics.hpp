#pragma once
// Joint torques: static (spec/robots.md "Masses": gravity only, the paper's assumption) and
// dynamic (issue 15: inverse dynamics, to measure what the static assumption neglects).
#include <vector>

#include "weldcpp/model/kinematics.hpp"

namespace weldcpp {

// spec/robots.md "Conventions": gravity is (0, 0, -9.81) m/s^2 in the world frame.
inline Eigen::Vector3d world_gravity() { return Eigen::Vector3d(0.0, 0.0, -9.81); }

// The torque each motor applies to hold the arm still at q, in N·m, with `gravity_in_base`
// the gravity vector expressed in the robot's base frame.
Vector6d gravity_torques(const Robot& robot, RobotData& data, const Vector6d& q,
                         const Eigen::Vector3d& gravity_in_base);

// Same, for a base placed at `base` in the world (floor, wall, ceiling mounts).
Vector6d gravity_torques(const Robot& robot, RobotData& data, const Vector6d& q, const Pose& base);

// A Lipschitz bound of the holding torques in joint space, independent of the configuration
// and of the gravity's direction (issue 11: the free spin's search skips KDL's RNE where it
// proves rule 5): for any q, q' and any gravity of magnitude |g|,
//   |tau_i(q') - tau_i(q)| <= |g| sum_j L(i, j) |q'_j - q_j|.
// Why it holds: tau_i = sum_{k >= i} m_k g . (z_i x (c_k - a_i)) over the bodies k that joint
// i carries (mass m_k, centre of mass c_k; z_i, a_i: joint i's axis and a point on it).
// Turning joint j moves the term of body k only if j <= k; the term's rate is then at most
// m_k |g| |c_k - a_j| for j >= i (c_k turns about axis j) and m_k |g| |c_k - a_i| for j < i
// (z_i and c_k - a_i turn rigidly). So |d tau_i / d q_j| <= |g| sum_{k >= max(i, j)} m_k
// D(max(i, j), k), with D(j, k) >= |c_k - a_j| at every configuration: the length of the
// chain's path from joint j's origin to body k's centre of mass (each step's length does not
// depend on q), integrated along the straight line from q to q'. Built from the arm chain's
// inertias, exactly those KDL's RNE uses.
Matrix6d gravity_torque_lipschitz(const Robot& robot);

// Inverse dynamics: the torque each motor applies, in N·m, for the arm at q to move with
// joint speeds qd (rad/s) and accelerations qdd (rad/s^2) under gravity, by KDL's recursive
// Newton-Euler solver (ChainIdSolver_RNE) on the bodies of the statics (the spec's masses,
// centres of mass and hose point mass) with the URDF's inertia tensors (urdf/make_urdf.py).
// With qd = qdd = 0 it equals gravity_torques. The solver is rebuilt only when the gravity
// in the base frame changes, so many samples at one base never allocate.
Vector6d inverse_dynamics(const Robot& robot, RobotData& data, const Vector6d& q, const Vector6d& qd,
                          const Vector6d& qdd, const Eigen::Vector3d& gravity_in_base);

// Same, for a base placed at `base` in the world.
Vector6d inverse_dynamics(const Robot& robot, RobotData& data, const Vector6d& q, const Vector6d& qd,
                          const Vector6d& qdd, const Pose& base);

// Joint accelerations along a sampled path (issue 15): central second differences of the
// joint positions q over the times t, on the samples the speeds use (finish_track): where
// sample i and both neighbours are tracked (finite q),
//   qdd_i = 2 [(q_{i+1} - q_i) / h_+ - (q_i - q_{i-1}) / h_-] / (h_- + h_+),
// second order in the step for evenly spaced times; at the end of a tracked run, the same
// difference over the three nearest tracked samples of the run (first order); zero on a run
// of one or two samples (no curvature to measure); NaN where q is not tracked. `qdd` is
// resized to q.size(). Accelerations of the path as welded, at constant travel speed: the
// start and stop ramps a controller adds are not part of the path.
void joint_accelerations(const std::vector<Vector6d>& q, const std::vector<double>& t, std::vector<Vector6d>& qdd);

}  // namespace weldcpp
