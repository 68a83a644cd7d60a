#pragma once
// Forward kinematics and the geometric Jacobian with KDL, for a Robot and its workspace.
// Hot-path calls (fk, link_poses, jacobian, gravity_torques, inverse_dynamics) do not
// allocate once the RobotData exists (cpp/tests/test_no_alloc.cpp proves it).
#include <memory>
#include <vector>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "weldcpp/model/robot.hpp"

namespace weldcpp {

// Per-thread workspace (Pinocchio's Data): the KDL solvers and their buffers. It keeps a
// reference to the Robot, which must outlive it, and its own copies of the robot's KDL
// chains: KDL::Joint caches its last pose in mutable members (joint.hpp: joint_pose,
// q_previous), so two threads sharing one chain corrupt each other's FK.
class RobotData {
 public:
  explicit RobotData(const Robot& robot);
  RobotData(const RobotData&) = delete;
  RobotData& operator=(const RobotData&) = delete;

  const Robot& robot;
  const KDL::Chain chain;      // copy of robot.chain()
  const KDL::Chain arm_chain;  // copy of robot.arm_chain()
  KDL::ChainFkSolverPos_recursive fk_solver;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q;
  KDL::JntArray tau;
  KDL::Jacobian jac;
  std::vector<KDL::Frame> joint_frames;  // frame of the child of joint k (0 = base), k = 0..6
  // Gravity solver, rebuilt only when the gravity in the base frame changes (a new base
  // placement), so that many configurations at one base never allocate.
  std::unique_ptr<KDL::ChainDynParam> dyn;
  Eigen::Vector3d dyn_gravity = Eigen::Vector3d::Constant(std::nan(""));
  // Inverse dynamics (RNE) solver, rebuilt the same way; it keeps a reference to arm_chain.
  std::unique_ptr<KDL::ChainIdSolver_RNE> rne;
  Eigen::Vector3d rne_gravity = Eigen::Vector3d::Constant(std::nan(""));
  KDL::JntArray qd, qdd;
  KDL::Wrenches f_ext;  // no external wrench (zeros), one per segment of arm_chain
};

// Throws std::invalid_argument naming `what` if q holds a NaN or an infinity.
void check_finite(const Vector6d& q, const char* what = "q");

// Pose of the tool frame in the base frame.
Pose fk(const Robot& robot, RobotData& data, const Vector6d& q);

// Poses of every link of robot.links(), in the frame `base` maps to (pass the identity for
// the base frame, a base placement for the world). `out` must hold robot.links().size().
void link_poses(const Robot& robot, RobotData& data, const Vector6d& q, const Pose& base, Pose* out);
// link_poses in two steps, for callers that need a few links only (the margin check):
// joint_frames walks the chain at q into data.joint_frames; link_pose then places link i.
void joint_frames(const Robot& robot, RobotData& data, const Vector6d& q);
Pose link_pose(const Robot& robot, const RobotData& data, size_t link, const Pose& base);

// Geometric Jacobian at the tool frame's origin, in the base frame: rows 0-2 linear
// velocity, rows 3-5 angular velocity.
Matrix6d jacobian(const Robot& robot, RobotData& data, const Vector6d& q);

Pose to_pose(const KDL::Frame& f);

}  // namespace weldcpp
