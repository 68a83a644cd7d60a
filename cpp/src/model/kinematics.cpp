#include "weldcpp/model/kinematics.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace weldcpp {

RobotData::RobotData(const Robot& r)
    : robot(r),
      chain(r.chain()),
      arm_chain(r.arm_chain()),
      fk_solver(chain),
      jac_solver(chain),
      q(r.chain().getNrOfJoints()),
      tau(r.chain().getNrOfJoints()),
      jac(r.chain().getNrOfJoints()),
      joint_frames(kDof + 1),
      qd(r.chain().getNrOfJoints()),
      qdd(r.chain().getNrOfJoints()),
      f_ext(r.arm_chain().getNrOfSegments(), KDL::Wrench::Zero()) {}

void check_finite(const Vector6d& q, const char* what) {
  if (!q.allFinite()) throw std::invalid_argument(std::string(what) + ": expected finite joint angles, got NaN or inf");
}

Pose to_pose(const KDL::Frame& f) {
  Pose p = Pose::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.linear()(i, j) = f.M(i, j);
    p.translation()(i) = f.p(i);
  }
  return p;
}

namespace {
void load(RobotData& d, const Vector6d& q) {
  check_finite(q);
  d.q.data = q;  // fixed size: copies into the preallocated vector
}
}  // namespace

Pose fk(const Robot&, RobotData& d, const Vector6d& q) {
  load(d, q);
  KDL::Frame f;
  const int rc = d.fk_solver.JntToCart(d.q, f);
  assert(rc >= 0);
  (void)rc;
  return to_pose(f);
}

void joint_frames(const Robot&, RobotData& d, const Vector6d& q) {
  check_finite(q);
  // Walk the chain once with KDL's Segment::pose, keeping the frame after each movable
  // joint; every link is one of those frames times its fixed offset.
  KDL::Frame f = KDL::Frame::Identity();
  d.joint_frames[0] = f;
  const KDL::Chain& chain = d.chain;  // the workspace's copy (see RobotData)
  int j = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain.getSegment(s);
    if (seg.getJoint().getType() != KDL::Joint::Fixed) {
      f = f * seg.pose(q[j]);
      d.joint_frames[++j] = f;
      if (j == kDof) return;  // the fixed segments after joint 6 are in the links' offsets
    } else {
      f = f * seg.pose(0.0);
    }
  }
}

Pose link_pose(const Robot& robot, const RobotData& d, size_t link, const Pose& base) {
  const LinkFrame& l = robot.links()[link];
  return base * to_pose(d.joint_frames[size_t(l.joint)] * l.offset);
}

void link_poses(const Robot& robot, RobotData& d, const Vector6d& q, const Pose& base, Pose* out) {
  joint_frames(robot, d, q);
  for (size_t i = 0; i < robot.links().size(); ++i) out[i] = link_pose(robot, d, i, base);
}

Matrix6d jacobian(const Robot&, RobotData& d, const Vector6d& q) {
  load(d, q);
  const int rc = d.jac_solver.JntToJac(d.q, d.jac);
  assert(rc >= 0);
  (void)rc;
  return d.jac.data;  // KDL: reference point at the end of the chain, base-frame axes
}

}  // namespace weldcpp
