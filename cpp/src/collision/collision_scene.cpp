// Scene: the named, placed environment objects (spec/cases.md: floor, walls, plates, tubes).
#include <atomic>
#include <stdexcept>

#include "weldcpp/collision/collision.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

std::uint64_t next_stamp() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

int Scene::object_index(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

int Scene::add(const std::string& name, CollisionShape shape, const Pose& pose, bool workpiece) {
  if (name.empty()) throw std::invalid_argument("name: a scene object needs a non-empty name");
  if (object_index(name) >= 0) throw std::invalid_argument("name: the scene already has an object named '" + name + "'");
  require_pose(pose, "pose of '" + name + "'");  // a rigid motion (weldcpp/io/validate.hpp)
  SceneObject o{name, std::move(shape), pose, workpiece, {}};
  // The world box once (the scene is static); for a mesh, around every vertex (tight).
  if (const TriangleMesh* m = o.shape.triangle_mesh()) {
    for (const auto& v : m->vertices) o.aabb.extend(pose * v);
  } else {
    o.aabb = o.shape.world_aabb(pose);
  }
  index_.emplace(name, static_cast<int>(objects_.size()));
  objects_.push_back(std::move(o));
  stamp_ = next_stamp();
  return static_cast<int>(objects_.size()) - 1;
}

int Scene::add_mesh(const std::string& name, const std::string& path, const Pose& pose,
                    const Eigen::Vector3d& scale, bool workpiece) {
  // Loading and building the hierarchy is the expensive part: share it between objects
  // made from the same file and scale (a scene reused for many bases never reloads).
  // A NaN scale would compare equivalent to any key: load_mesh refuses it (throws) first.
  if (!scale.allFinite()) load_mesh(path, scale);
  const auto key = std::make_pair(path, std::array<double, 3>{scale.x(), scale.y(), scale.z()});
  const auto cached = mesh_cache_.find(key);
  if (cached != mesh_cache_.end()) return add(name, cached->second, pose, workpiece);
  CollisionShape shape = CollisionShape::mesh(std::make_shared<const TriangleMesh>(load_mesh(path, scale)));
  const int index = add(name, shape, pose, workpiece);
  mesh_cache_.emplace(key, shape);
  return index;
}

int Scene::add_box(const std::string& name, const Eigen::Vector3d& size, const Pose& pose, bool workpiece) {
  return add(name, CollisionShape::box(size), pose, workpiece);
}

int Scene::add_cylinder(const std::string& name, double radius, double length, const Pose& pose, bool workpiece) {
  return add(name, CollisionShape::cylinder(radius, length), pose, workpiece);
}

int Scene::add_sphere(const std::string& name, double radius, const Pose& pose, bool workpiece) {
  return add(name, CollisionShape::sphere(radius), pose, workpiece);
}

}  // namespace weldcpp
