#pragma once
// Standard Denavit-Hartenberg parameters recovered from a robot's joint axes (the URDF,
// not hard-coded tables), for the closed-form IK (issue 3) and the robot summary.
#include <array>

#include "weldcpp/model/robot.hpp"

namespace weldcpp {

// Row i maps DH frame i-1 to frame i: Rz(theta_i) Tz(d) Tx(a) Rx(alpha), with
// theta_i = q_i + offset (spec/robots.md "Conventions"; the bundled robots have no offset).
struct DhRow {
  double d = 0, a = 0, alpha = 0, offset = 0;
};

struct DhModel {
  std::array<DhRow, kDof> rows;
  Pose base_to_frame0 = Pose::Identity();  // DH frame 0 in the URDF base frame
  Pose frame6_to_tool = Pose::Identity();  // the tool frame in DH frame 6
};

// Frames are built from the joint axes at q = 0: z_{i-1} along joint i's axis (its URDF
// direction, so that theta grows with q), x_i along the common normal from axis i to axis
// i+1 (a_i >= 0), the normal through o_{i-1} when the axes are parallel (d_i = 0), and
// for intersecting axes the sign that keeps |offset| <= pi/2. Frame 0 has its origin on
// axis 1 at the foot of the base origin and x_0 along the base x (or y) axis projected.
// Frame 6 is the robot's link "flange" when it exists with z along axis 6 and its origin
// on axis 6 (so the bundled robots give the spec's d_6); otherwise its origin is the foot
// of the tool frame's origin on axis 6, with a_6 = alpha_6 = 0.
DhModel extract_dh(const Robot& robot);

// The same chain in the convention robot makers publish (UR's tables, for example), for
// Robot.dh() and the robot listing (issue 28): DH frame 0 is joint 1's parent link when its
// z lies along axis 1 (else extract_dh's frame 0), and x_1..x_5 are turned so that every
// offset lies within +-pi/2, so a_i may be negative. Frame 6 is extract_dh's. The IK keeps
// extract_dh's frames (a_i >= 0), on which its posture labels are defined.
DhModel published_dh(const Robot& robot);

// The DH chain's pose of frame k (0..6) at q, in DH frame 0.
Pose dh_frame(const DhModel& dh, const Vector6d& q, int k);

// Tool pose in the URDF base frame from the DH model: base_to_frame0 * T06(q) * frame6_to_tool.
Pose dh_tool_pose(const DhModel& dh, const Vector6d& q);

inline Pose dh_transform(const DhRow& r, double theta) {
  Pose T = Pose::Identity();
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
  T.matrix() << ct, -st * ca, st * sa, r.a * ct, st, ct * ca, -ct * sa, r.a * st, 0, sa, ca, r.d, 0, 0, 0, 1;
  return T;
}

}  // namespace weldcpp
