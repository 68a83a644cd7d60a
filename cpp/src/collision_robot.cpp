// RobotCollisionModel: the URDF's <collision> elements as FCL shapes, built once per robot.
#include <stdexcept>

#include "weldcpp/collision.hpp"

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

}  // namespace

RobotCollisionModel::RobotCollisionModel(const Robot& robot, const std::string& nozzle_link)
    : link_count_(robot.links().size()) {
  const auto& links = robot.links();
  for (size_t i = 0; i < links.size(); ++i)
    for (const auto& e : links[i].collisions)
      shapes_.push_back(RobotShape{static_cast<int>(i), links[i].joint, links[i].name == nozzle_link, e.origin,
                                   make_shape(e, links[i].name)});
  for (size_t a = 0; a < shapes_.size(); ++a)
    for (size_t b = a + 1; b < shapes_.size(); ++b)
      if (!allowed_self_collision(shapes_[a], shapes_[b])) self_pairs_.emplace_back(int(a), int(b));
}

}  // namespace weldcpp
