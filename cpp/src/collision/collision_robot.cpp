// RobotCollisionModel: the URDF's <collision> elements as FCL shapes, built once per robot.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "weldcpp/collision/collision.hpp"

namespace weldcpp {
namespace {

CollisionShape make_shape(const CollisionElement& e, const std::string& link) {
  try {
    switch (e.type) {
      case CollisionElement::Type::Box: return CollisionShape::box(e.size);
      case CollisionElement::Type::Cylinder: return CollisionShape::cylinder(e.size[0], e.size[1]);
      case CollisionElement::Type::Sphere: return CollisionShape::sphere(e.size[0]);
      case CollisionElement::Type::Mesh:
        // design.md: STL has no unit, the URDF's scale says it.
        return CollisionShape::mesh(std::make_shared<const TriangleMesh>(load_mesh(e.mesh_path, e.scale)));
    }
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument("collision geometry of link '" + link + "': " + err.what());
  }
  throw std::invalid_argument("collision geometry of link '" + link + "': unknown type");
}

// The largest distance from the shape's frame origin to a point of the shape.
double bounding_radius(const CollisionShape& shape) {
  if (const TriangleMesh* mesh = shape.triangle_mesh()) {
    double r = 0.0;
    for (const auto& v : mesh->vertices) r = std::max(r, v.norm());
    return r;
  }
  const auto& g = shape.geometry();
  switch (g.getNodeType()) {
    case fcl::GEOM_SPHERE: return static_cast<const fcl::Sphered&>(g).radius;
    case fcl::GEOM_BOX: return 0.5 * static_cast<const fcl::Boxd&>(g).side.norm();
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      return std::hypot(c.radius, 0.5 * c.lz);
    }
    default: return std::numeric_limits<double>::infinity();
  }
}

// RobotShape::motion_radius of every shape. A point p of a body behind joint j moves, while
// the joints turn from q0 to q1 along a straight line, by at most the integral of
// sum_j |dq_j| * |p - o_j| (o_j: a point on joint j's axis), and |p - o_j| is at most the
// distances between consecutive axis points up to the body's own joint, plus the distance
// from that joint's axis point to the shape's frame origin, plus the shape's bounding
// radius: all fixed within one rigid body, so measured once, at q = 0.
void set_motion_radii(const Robot& robot, std::vector<RobotShape>& shapes) {
  const KDL::Chain& chain = robot.chain();
  std::vector<Eigen::Vector3d> axis_point(kDof + 1, Eigen::Vector3d::Zero());
  bool revolute = true;
  KDL::Frame f = KDL::Frame::Identity();
  int j = 0;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain.getSegment(s);
    const KDL::Joint& joint = seg.getJoint();
    if (joint.getType() != KDL::Joint::Fixed) {
      revolute = revolute && (joint.getType() == KDL::Joint::RotAxis || joint.getType() == KDL::Joint::RotX ||
                              joint.getType() == KDL::Joint::RotY || joint.getType() == KDL::Joint::RotZ);
      const KDL::Vector o = f * joint.JointOrigin();
      if (++j <= kDof) axis_point[j] = Eigen::Vector3d(o.x(), o.y(), o.z());
    }
    f = f * seg.pose(0.0);
  }
  RobotData data(robot);
  std::vector<Pose> links(robot.links().size());
  link_poses(robot, data, Vector6d::Zero(), Pose::Identity(), links.data());
  for (RobotShape& shape : shapes) {
    shape.motion_radius.setZero();
    if (shape.body < 1) continue;  // on the base: the joints do not move it
    if (!revolute || j != kDof) {
      shape.motion_radius.setConstant(std::numeric_limits<double>::infinity());
      continue;
    }
    const Eigen::Vector3d centre = (links[size_t(shape.link)] * shape.origin).translation();
    double r = (centre - axis_point[size_t(shape.body)]).norm() + bounding_radius(shape.shape);
    for (int k = shape.body; k >= 1; --k) {
      shape.motion_radius[k - 1] = r;
      if (k > 1) r += (axis_point[size_t(k)] - axis_point[size_t(k - 1)]).norm();
    }
  }
}

}  // namespace

RobotCollisionModel::RobotCollisionModel(const Robot& robot, const std::string& nozzle_link)
    : link_count_(robot.links().size()) {
  const auto& links = robot.links();
  for (size_t i = 0; i < links.size(); ++i)
    for (const auto& e : links[i].collisions)
      shapes_.push_back(RobotShape{static_cast<int>(i), links[i].joint, links[i].name == nozzle_link, e.origin,
                                   make_shape(e, links[i].name)});
  set_motion_radii(robot, shapes_);
  for (size_t a = 0; a < shapes_.size(); ++a)
    for (size_t b = a + 1; b < shapes_.size(); ++b)
      if (!allowed_self_collision(shapes_[a], shapes_[b])) {
        self_pairs_.emplace_back(int(a), int(b));
        // The joints up to the nearer body move both together: only those between the two
        // bodies move the farther one relative to the nearer one.
        const RobotShape &near = shapes_[a].body <= shapes_[b].body ? shapes_[a] : shapes_[b];
        const RobotShape &far = &near == &shapes_[a] ? shapes_[b] : shapes_[a];
        Vector6d w = far.motion_radius;
        w.head(std::max(0, std::min(kDof, near.body))).setZero();
        self_pair_motion_.push_back(w);
      }
}

}  // namespace weldcpp
