#include "weldcpp/model/dh.hpp"

#include <cmath>
#include <stdexcept>

#include "weldcpp/model/kinematics.hpp"

namespace weldcpp {
namespace {

constexpr double kEps = 1e-9;

struct Line {
  Eigen::Vector3d p, u;  // a point and the unit direction
};

double signed_angle(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& z) {
  const Eigen::Vector3d t = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (t - t.dot(z) * z).normalized();
}

double wrap(double angle) {
  const double w = std::remainder(angle, 2 * M_PI);
  return w <= -M_PI ? w + 2 * M_PI : w;
}

// Joint axes at q = 0 in the base frame, walked along the KDL chain (a workspace's copy:
// Segment::pose writes KDL::Joint's cache); `parent1` gets joint 1's parent link frame.
std::array<Line, kDof> joint_axes(const KDL::Chain& chain, Pose* parent1 = nullptr) {
  std::array<Line, kDof> axes;
  KDL::Frame f = KDL::Frame::Identity();
  int j = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain.getSegment(s);
    if (seg.getJoint().getType() != KDL::Joint::Fixed) {
      if (j == 0 && parent1) *parent1 = to_pose(f);
      const KDL::Vector p = f * seg.getJoint().JointOrigin();
      const KDL::Vector u = f.M * seg.getJoint().JointAxis();
      axes[j].p = Eigen::Vector3d(p.x(), p.y(), p.z());
      axes[j].u = Eigen::Vector3d(u.x(), u.y(), u.z()).normalized();
      ++j;
    }
    f = f * seg.pose(0.0);
  }
  return axes;
}

}  // namespace

DhModel extract_dh(const Robot& robot) {
  RobotData data(robot);
  const auto axes = joint_axes(data.chain);
  std::vector<Pose> links(robot.links().size());
  link_poses(robot, data, Vector6d::Zero(), Pose::Identity(), links.data());
  const Pose tool = links[robot.link_index(robot.tool_link())];

  DhModel dh;
  // Frame 0.
  Eigen::Vector3d z = axes[0].u;
  Eigen::Vector3d o = axes[0].p + (-axes[0].p).dot(z) * z;  // foot of the base origin on axis 1
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(z) * z;
  x.normalize();
  dh.base_to_frame0.linear() << x, z.cross(x), z;
  dh.base_to_frame0.translation() = o;

  // Frames 1..5 from consecutive axes.
  for (int i = 0; i < kDof - 1; ++i) {
    const Line& next = axes[i + 1];
    const Eigen::Vector3d n = z.cross(next.u);
    Eigen::Vector3d foot_here, foot_next;  // ends of the common normal on axis i+1 and i+2
    Eigen::Vector3d x_new;
    if (n.norm() > kEps) {
      // Closest points of the lines o + t z and next.p + s next.u.
      const Eigen::Vector3d w = o - next.p;
      const double b = z.dot(next.u), dd = z.dot(w), e = next.u.dot(w), den = 1 - b * b;
      const double t = (b * e - dd) / den, s = (e - b * dd) / den;
      foot_here = o + t * z;
      foot_next = next.p + s * next.u;
      const Eigen::Vector3d between = foot_next - foot_here;
      if (between.norm() > kEps) {
        x_new = between.normalized();
      } else {  // intersecting axes: x = +-(z x z'), keeping the offset within +-pi/2
        x_new = n.normalized();
        if (x_new.dot(x) < -kEps) x_new = -x_new;
      }
    } else {  // parallel axes: the common normal through o (d = 0)
      foot_here = o;
      foot_next = next.p + (o - next.p).dot(next.u) * next.u;
      const Eigen::Vector3d between = foot_next - foot_here;
      x_new = between.norm() > kEps ? Eigen::Vector3d(between.normalized()) : x;
    }
    DhRow& row = dh.rows[i];
    row.d = (foot_here - o).dot(z);
    row.a = (foot_next - foot_here).dot(x_new);
    row.alpha = signed_angle(z, next.u, x_new);
    row.offset = signed_angle(x, x_new, z);
    z = next.u;
    x = x_new;
    o = foot_next;
  }

  // Frame 6: the flange if it sits on axis 6 along it, else the foot of the tool origin.
  Pose frame6 = Pose::Identity();
  const int flange = robot.link_index("flange");
  Eigen::Vector3d o6, x6;
  if (flange >= 0 && links[flange].linear().col(2).cross(z).norm() < 1e-9 &&
      (links[flange].translation() - o).cross(z).norm() < 1e-9) {
    o6 = links[flange].translation();
    x6 = links[flange].linear().col(0);
  } else {
    o6 = o + (tool.translation() - o).dot(z) * z;
    x6 = tool.linear().col(0) - tool.linear().col(0).dot(z) * z;
    x6 = x6.norm() > 1e-6 ? Eigen::Vector3d(x6.normalized()) : any_perpendicular(z);
  }
  DhRow& last = dh.rows[kDof - 1];
  last.d = (o6 - o).dot(z);
  last.a = 0.0;
  last.alpha = 0.0;
  last.offset = signed_angle(x, x6, z);
  frame6.linear() << x6, z.cross(x6), z;
  frame6.translation() = o6;
  dh.frame6_to_tool = frame6.inverse() * tool;
  return dh;
}

DhModel published_dh(const Robot& robot) {
  DhModel dh = extract_dh(robot);
  Pose parent = Pose::Identity();
  {
    RobotData data(robot);
    joint_axes(data.chain, &parent);
  }
  // Frame 0: joint 1's parent link when its z lies along axis 1 (UR's base_link_inertia),
  // slid along the axis to its origin and turned about it to its x:
  // frame0' = frame0 Rz(phi) Tz(h), so row 1 loses phi from its offset and h from its d.
  const Eigen::Vector3d z0 = dh.base_to_frame0.linear().col(2), x0 = dh.base_to_frame0.linear().col(0);
  if (parent.linear().col(2).dot(z0) > 1 - 1e-9) {
    const double phi = signed_angle(x0, parent.linear().col(0), z0);
    const double h = (parent.translation() - dh.base_to_frame0.translation()).dot(z0);
    dh.base_to_frame0 = dh.base_to_frame0 * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, h);
    dh.rows[0].offset = wrap(dh.rows[0].offset - phi);
    dh.rows[0].d -= h;
  }
  // x_1..x_5 turned by pi where that brings the offset within +-pi/2: frame i' = frame i Rz(pi)
  // negates a_i and alpha_i, adds pi to offset_i and takes pi from offset_i+1. Frame 6 stays
  // the flange (or the tool's foot) that extract_dh chose.
  for (int i = 0; i + 1 < kDof; ++i) {
    DhRow& row = dh.rows[size_t(i)];
    row.offset = wrap(row.offset);
    if (std::abs(row.offset) > M_PI / 2 + kEps) {
      row.a = -row.a;
      row.alpha = -row.alpha;
      row.offset = wrap(row.offset + M_PI);
      dh.rows[size_t(i) + 1].offset -= M_PI;
    }
  }
  dh.rows[kDof - 1].offset = wrap(dh.rows[kDof - 1].offset);
  for (DhRow& row : dh.rows) {
    row.alpha = wrap(row.alpha);
    if (std::abs(row.offset) < 1e-12) row.offset = 0.0;
    row.a += 0.0, row.alpha += 0.0, row.offset += 0.0;  // -0 (from the negations) reads 0
  }
  return dh;
}

Pose dh_frame(const DhModel& dh, const Vector6d& q, int k) {
  Pose T = Pose::Identity();
  for (int i = 0; i < k; ++i) T = T * dh_transform(dh.rows[i], q[i] + dh.rows[i].offset);
  return T;
}

Pose dh_tool_pose(const DhModel& dh, const Vector6d& q) {
  return dh.base_to_frame0 * dh_frame(dh, q, kDof) * dh.frame6_to_tool;
}

}  // namespace weldcpp
