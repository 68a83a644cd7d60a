// spec/robots.md "Collision geometry": the allowed-collision list. Every exclusion is here
// and nowhere else; a pair not excluded here is checked with the margin.
#include "weldcpp/collision/collision.hpp"

namespace weldcpp {

bool allowed_self_collision(const RobotShape& a, const RobotShape& b) {
  // Links joined by fixed joints are one rigid body (link6, flange, torch, nozzle, camera):
  // their shapes touch by construction and can never move against each other.
  if (a.body == b.body) return true;
  // Adjacent links: the bodies either side of one joint (body k-1 and body k around joint
  // k on the serial chain) share the actuator between them.
  return a.body - b.body == 1 || b.body - a.body == 1;
}

bool allowed_scene_collision(const RobotShape& s, const SceneObject& object, bool is_mount) {
  // The base against the surface it is mounted on (floor, wall, pedestal, tube).
  if (s.body == 0 && is_mount) return true;
  // The nozzle (the torch's last 0.03 m, 15 mm from the joint by design) against the
  // workpiece it welds.
  if (s.nozzle && object.workpiece) return true;
  return false;
}

}  // namespace weldcpp
