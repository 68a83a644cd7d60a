#pragma once
// The robot model (Pinocchio's Model/Data split, design.md): built once from a URDF,
// immutable afterwards, shared by every thread; per-thread workspaces live in RobotData.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

#include "weldcpp/types.hpp"

namespace weldcpp {

// One URDF <collision> element of a link (spec/robots.md "Collision geometry"): a box
// (size = edge lengths), a cylinder along its local z (size = radius, length, -), a sphere
// (size = radius, -, -) or a mesh file (mesh_path, resolved against the URDF's folder, with
// the URDF's per-axis scale), placed at `origin` in the link frame. Only the description is
// kept here; the collision module turns it into FCL geometry.
struct CollisionElement {
  enum class Type { Box, Cylinder, Sphere, Mesh };
  Type type = Type::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_path;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Pose origin = Pose::Identity();
};

// Where a link sits in the kinematic chain: its frame is the frame of the child link of
// movable joint `joint` (0 = the base frame, 1..6 = after joint 1..6), times `offset`,
// the product of the fixed joints between them. Links off the base-to-tool path (a camera
// on the torch, a hose package on the upper arm) are placed the same way.
struct LinkFrame {
  std::string name;
  int joint = 0;
  KDL::Frame offset;
  std::vector<CollisionElement> collisions;
};

class Robot {
 public:
  // Parses a URDF file (urdfdom) and converts the path from the root link to `tool` into
  // a KDL chain of six revolute (or continuous) joints plus fixed segments.
  // Throws std::invalid_argument with a message naming the file and the problem.
  static Robot from_urdf_file(const std::string& path, const std::string& tool = "weld_tip");
  static Robot from_urdf_string(const std::string& xml, const std::string& tool = "weld_tip",
                                const std::string& source = "<string>");

  const std::string& name() const { return name_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tool_link() const { return tool_link_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<LinkFrame>& links() const { return links_; }
  // The chain from the base link to the tool frame; each movable segment carries the
  // inertia of its body and of every link fixed to it.
  const KDL::Chain& chain() const { return chain_; }
  // The chain up to the child of joint 6: every inertia sits on it (fixed links are lumped
  // into the body they move with), so the statics need no more (dynamics.cpp).
  const KDL::Chain& arm_chain() const { return arm_chain_; }
  // spec/robots.md "Limits": <limit velocity= effort=> of each joint (rad/s, N·m).
  const Vector6d& speed_limits() const { return speed_limits_; }
  const Vector6d& torque_limits() const { return torque_limits_; }
  // spec/robots.md "Joint position limits": a revolute joint's <limit lower= upper=> (rad);
  // a continuous joint is unlimited (-inf, +inf). Rule 0 of feasibility checks the tracked,
  // unwrapped angle against them (evaluation.hpp, kRuleLimit).
  const Vector6d& position_lower() const { return position_lower_; }
  const Vector6d& position_upper() const { return position_upper_; }
  // Whether some joint has a finite position limit (false for the paper's arms).
  bool has_position_limits() const { return has_position_limits_; }
  // The paper's normalisation length for the criteria (spec/robots.md: L_arm). Defaults to
  // upper arm plus forearm at the zero posture; the bundled robots set the paper's values.
  double l_arm() const { return l_arm_; }
  void set_l_arm(double l_arm);

  // Index into links() of a link by name, or -1.
  int link_index(const std::string& name) const;

 private:
  friend struct UrdfConverter;
  std::string name_, base_link_, tool_link_;
  std::vector<std::string> joint_names_;
  std::vector<LinkFrame> links_;
  KDL::Chain chain_, arm_chain_;
  Vector6d speed_limits_ = Vector6d::Zero();
  Vector6d torque_limits_ = Vector6d::Zero();
  Vector6d position_lower_ = Vector6d::Constant(-std::numeric_limits<double>::infinity());
  Vector6d position_upper_ = Vector6d::Constant(std::numeric_limits<double>::infinity());
  bool has_position_limits_ = false;
  double l_arm_ = 0.0;
};

}  // namespace weldcpp
