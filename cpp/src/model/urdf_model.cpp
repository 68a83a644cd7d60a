// URDF (urdfdom) -> weldcpp::Robot: our own converter to a KDL chain (design.md: no
// kdl_parser, which pulls in ROS).
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>

#include "weldcpp/model/robot.hpp"
#include "weldcpp/io/validate.hpp"
#include "model/xml_depth.hpp"

namespace weldcpp {
namespace {

// urdfdom reports parse errors through console_bridge (and would print them): collect
// them instead, so that the exception carries them and the library prints nothing.
// Errors are kept apart: urdfdom logs an error and drops the element it could not parse
// (a <mass value="nan">, a <box size="nan ...">) yet returns a model (issue 16).
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) append(messages, text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) append(errors, text);
  }
  std::string messages, errors;

 private:
  static void append(std::string& to, const std::string& text) {
    if (!to.empty()) to += "; ";
    to += text;
  }
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// A URDF <inertial> as a KDL inertia about the link frame's origin, in the link frame.
KDL::RigidBodyInertia to_kdl(const urdf::Inertial& in) {
  const KDL::Frame origin = to_kdl(in.origin);
  // URDF gives the inertia tensor in the inertial frame, about the centre of mass.
  const KDL::RotationalInertia at_com(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
  // Rotate it into the link frame (KDL rotates rigid-body inertias, not rotational ones).
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), at_com);
  return KDL::RigidBodyInertia(in.mass, origin.p, rotated.getRotationalInertia());
}

// A number as the URDF would write it (shortest round trip, not std::to_string's 6 decimals).
std::string number(double x) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

bool is_movable(const urdf::Joint& j) {
  return j.type != urdf::Joint::FIXED;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

Pose to_pose(const urdf::Pose& p) {
  Pose out = Pose::Identity();
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

// A link's <collision> elements as descriptions (the collision module builds the FCL
// shapes). Relative mesh paths and file:// URIs are resolved against `base_dir`, the URDF's
// folder; package:// URIs need a ROS workspace and are refused here with the link named.
std::vector<CollisionElement> collisions_of(const urdf::Link& link, const std::string& base_dir,
                                            const std::function<void(const std::string&)>& fail) {
  std::vector<CollisionElement> out;
  for (const auto& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    CollisionElement e;
    e.origin = to_pose(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        e.type = CollisionElement::Type::Box;
        e.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
        e.type = CollisionElement::Type::Cylinder;
        e.size = Eigen::Vector3d(y.radius, y.length, 0.0);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
        e.type = CollisionElement::Type::Sphere;
        e.size = Eigen::Vector3d(s.radius, 0.0, 0.0);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
        e.type = CollisionElement::Type::Mesh;
        std::string file = m.filename;
        if (file.rfind("file://", 0) == 0) file = file.substr(7);
        if (file.rfind("package://", 0) == 0)
          fail("link '" + link.name + "': mesh '" + m.filename + "' is a package:// URI; use a path relative to the URDF");
        if (!file.empty() && file[0] != '/' && !base_dir.empty()) file = base_dir + "/" + file;
        e.mesh_path = file;
        e.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        break;
      }
      default:
        fail("link '" + link.name + "': unsupported collision geometry");
    }
    if (!e.size.allFinite() || (e.type != CollisionElement::Type::Mesh && (e.size.array() < 0.0).any()))
      fail("link '" + link.name + "': collision geometry with a negative or non-finite size");
    out.push_back(std::move(e));
  }
  return out;
}

// issue 16: the links and joints must form a tree. urdfdom accepts a link that is the child
// of two joints (two chains to it) and a loop of joints hung off the tree (joint 1 under
// link 6): walking up from such a link never reaches the root, and never ends.
void require_tree(const urdf::ModelInterface& model, const urdf::Link& root,
                  const std::function<void(const std::string&)>& fail) {
  std::map<std::string, std::string> parent_joint;  // child link -> its joint
  for (const auto& [name, joint] : model.joints_) {
    const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, name);
    if (!fresh)
      fail("link '" + joint->child_link_name + "' is the child of two joints ('" + it->second + "' and '" + name +
           "'): more than one chain leads to it (a kinematic loop); a URDF must be a tree");
  }
  std::set<std::string> reached{root.name};
  std::vector<const urdf::Link*> todo{&root};
  while (!todo.empty()) {
    const urdf::Link* l = todo.back();
    todo.pop_back();
    for (const auto& c : l->child_links)
      if (c && reached.insert(c->name).second) todo.push_back(c.get());
  }
  if (reached.size() == model.links_.size()) return;
  std::string lost;
  for (const auto& kv : model.links_)
    if (!reached.count(kv.first)) lost += (lost.empty() ? "" : ", ") + kv.first;
  fail("links not connected to the root link '" + root.name + "' (a kinematic loop of joints?): " + lost);
}

bool finite(const urdf::Vector3& v, double limit = kMaxLength) {
  return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;  // false for NaN
}
bool finite(const urdf::Pose& p) {
  return finite(p.position) && std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) &&
         std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

// issue 16: every number of the model finite, lengths within kMaxLength. urdfdom reads
// "inf" and "1e999" as infinities and keeps them; they would come out as NaN poses or
// torques far from the file.
void require_finite_numbers(const urdf::ModelInterface& model, const std::function<void(const std::string&)>& fail) {
  for (const auto& [name, j] : model.joints_) {
    const std::string at = "joint '" + name + "': ";
    if (!finite(j->parent_to_joint_origin_transform))
      fail(at + "<origin> expected finite numbers (xyz within " + std::to_string(int(kMaxLength)) + " m)");
    if (!finite(j->axis, 1e300)) fail(at + "<axis xyz> expected finite numbers");
    if (j->limits && !(std::isfinite(j->limits->lower) && std::isfinite(j->limits->upper) &&
                       std::isfinite(j->limits->velocity) && std::isfinite(j->limits->effort)))
      fail(at + "<limit> expected finite numbers");
  }
  for (const auto& [name, l] : model.links_) {
    const std::string at = "link '" + name + "': ";
    if (const auto& in = l->inertial) {
      const double v[] = {in->mass, in->ixx, in->ixy, in->ixz, in->iyy, in->iyz, in->izz};
      for (double x : v)
        if (!std::isfinite(x)) fail(at + "<inertial> expected finite mass and inertia");
      if (!finite(in->origin)) fail(at + "<inertial><origin> expected finite numbers");
    }
    for (const auto& c : l->collision_array) {
      if (!c) continue;
      if (!finite(c->origin)) fail(at + "<collision><origin> expected finite numbers");
      if (c->geometry && c->geometry->type == urdf::Geometry::MESH &&
          !finite(static_cast<const urdf::Mesh&>(*c->geometry).scale))
        fail(at + "<mesh scale> expected finite numbers");
    }
  }
}

}  // namespace

struct UrdfConverter {
  static Robot convert(const urdf::ModelInterface& model, const std::string& tool, const std::string& source,
                       const std::string& base_dir);
};

Robot UrdfConverter::convert(const urdf::ModelInterface& model, const std::string& tool,
                             const std::string& source, const std::string& base_dir) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(source + ": " + what); };

  urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) fail("the URDF has no root link");
  require_tree(model, *root, fail);
  require_finite_numbers(model, fail);
  urdf::LinkConstSharedPtr tool_link = model.getLink(tool);
  if (!tool_link) {
    std::string names;
    for (const auto& kv : model.links_) names += (names.empty() ? "" : ", ") + kv.first;
    fail("unknown tool frame '" + tool + "'; the links are: " + names);
  }

  // The path root -> tool, as joints in order.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tool_link; l->parent_joint; l = l->getParent())
    path.insert(path.begin(), l->parent_joint);

  Robot r;
  r.name_ = model.getName();
  r.base_link_ = root->name;
  r.tool_link_ = tool;

  // Movable joints on the path: spec/robots.md, six revolute (continuous) joints.
  std::vector<std::string> movable;
  for (const auto& j : path) {
    if (!is_movable(*j)) continue;
    if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS)
      fail("joint '" + j->name + "' is " + type_name(j->type) +
           "; the chain from '" + root->name + "' to '" + tool + "' must have six revolute joints");
    movable.push_back(j->name);
  }
  if (movable.size() != static_cast<size_t>(kDof))
    fail("the chain from '" + root->name + "' to '" + tool + "' has " + std::to_string(movable.size()) +
         " revolute joints, expected 6");
  r.joint_names_ = movable;

  for (int i = 0; i < kDof; ++i) {
    const auto j = model.getJoint(movable[i]);
    if (!j->limits || !(j->limits->velocity > 0.0) || !(j->limits->effort > 0.0))
      fail("joint '" + j->name + "' needs <limit velocity= effort=> with positive values (docs/robots.md, Your own robot)");
    r.speed_limits_[i] = j->limits->velocity;
    r.torque_limits_[i] = j->limits->effort;
    // spec/robots.md "Joint position limits": a revolute joint's lower and upper bound its
    // angle (urdfdom reads a missing one as 0, the URDF default); a continuous joint keeps
    // the unlimited default. An empty range cannot be tracked (and lower = upper = 0 is
    // what a revolute joint without lower and upper gets), so both are refused by name.
    if (j->type != urdf::Joint::REVOLUTE) continue;
    const double lower = j->limits->lower, upper = j->limits->upper;
    if (!(lower < upper))
      fail("joint '" + j->name + "': <limit lower=\"" + number(lower) + "\" upper=\"" + number(upper) +
           "\"> expected lower < upper (radians; a revolute joint without lower and upper has both 0: give them, "
           "or make the joint continuous)");
    r.position_lower_[i] = lower;
    r.position_upper_[i] = upper;
    r.has_position_limits_ = true;
  }
  auto movable_index = [&](const std::string& joint) -> int {
    for (int i = 0; i < kDof; ++i)
      if (movable[i] == joint) return i + 1;
    return -1;
  };

  // Every link: the movable joint it hangs on and the fixed offset from that joint's child.
  std::vector<KDL::RigidBodyInertia> body(kDof + 1, KDL::RigidBodyInertia::Zero());
  std::vector<std::string> names;
  for (const auto& kv : model.links_) names.push_back(kv.first);
  // Order the links as the tree is walked from the root, so that names come out stable.
  std::vector<urdf::LinkConstSharedPtr> order{root};
  for (size_t k = 0; k < order.size(); ++k)
    for (const auto& c : order[k]->child_links) order.push_back(c);
  for (const auto& link : order) {
    KDL::Frame offset = KDL::Frame::Identity();
    urdf::LinkConstSharedPtr l = link;
    int joint = 0;
    while (l->parent_joint) {
      if (is_movable(*l->parent_joint)) {
        joint = movable_index(l->parent_joint->name);
        if (joint < 0)
          fail("link '" + link->name + "' moves with joint '" + l->parent_joint->name +
               "', which is not on the chain from '" + root->name + "' to '" + tool + "'");
        break;
      }
      offset = to_kdl(l->parent_joint->parent_to_joint_origin_transform) * offset;
      l = l->getParent();
    }
    r.links_.push_back(LinkFrame{link->name, joint, offset, collisions_of(*link, base_dir, fail)});
    // A link fixed to a body moves with it: lump its inertia into that body. Inertia of
    // links fixed to the base is carried by the mount and does not load any joint.
    if (link->inertial && joint > 0) {
      if (!(link->inertial->mass >= 0.0) || !std::isfinite(link->inertial->mass))
        fail("link '" + link->name + "' has an invalid mass");
      body[joint] = body[joint] + offset * to_kdl(*link->inertial);
    }
  }

  // The KDL chain: one segment per joint on the path, tip = child link frame. A URDF joint
  // maps its child as origin * Rot(axis, q); KDL's Segment::pose(q) = joint.pose(q) * f_tip
  // gives the same with the axis expressed in the parent frame through the origin point.
  int count = 0;
  for (const auto& j : path) {
    const KDL::Frame origin = to_kdl(j->parent_to_joint_origin_transform);
    if (is_movable(*j)) {
      ++count;
      const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
      if (axis.Norm() < 1e-12) fail("joint '" + j->name + "' has a zero axis");
      const KDL::Joint kj(j->name, origin.p, origin.M * (axis / axis.Norm()), KDL::Joint::RotAxis);
      r.chain_.addSegment(KDL::Segment(j->child_link_name, kj, origin, body[count]));
      r.arm_chain_ = r.chain_;
    } else {
      r.chain_.addSegment(KDL::Segment(j->child_link_name, KDL::Joint(j->name, KDL::Joint::Fixed), origin));
    }
  }

  // spec/robots.md: L_arm; default = upper arm + forearm lengths at the zero posture:
  // |joint 3 - joint 2| + |joint 5 - joint 3| between the joints' origins.
  std::vector<KDL::Vector> joint_origin;
  KDL::Frame f = KDL::Frame::Identity();
  for (const auto& j : path) {
    f = f * to_kdl(j->parent_to_joint_origin_transform);
    if (is_movable(*j)) joint_origin.push_back(f.p);
  }
  r.l_arm_ = (joint_origin[2] - joint_origin[1]).Norm() + (joint_origin[4] - joint_origin[2]).Norm();
  return r;
}

namespace {
Robot parse(const std::string& xml, const std::string& tool, const std::string& source, const std::string& base_dir) {
  require_xml_depth(xml, source);  // before TinyXML, which recurses per level (issue 16)
  urdf::ModelInterfaceSharedPtr model;
  std::string messages, errors;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CollectingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (...) {
      console_bridge::useOutputHandler(previous);
      throw;
    }
    console_bridge::useOutputHandler(previous);
    messages = handler.messages;
    errors = handler.errors;
  }
  if (!model)
    throw std::invalid_argument(source + ": not a valid URDF" + (messages.empty() ? "" : " (" + messages + ")"));
  // A model with parse errors lacks the elements urdfdom dropped: a mass (wrong torques) or
  // a collision body (missed collisions). urdfdom's messages name the link and element.
  if (!errors.empty()) throw std::invalid_argument(source + ": invalid URDF element (urdfdom would drop it): " + errors);
  // urdfdom's links hold their children by shared_ptr: a loop of joints is a cycle that is
  // never freed (LeakSanitizer, scripts/asan.sh). Break every link's child lists once the
  // model is converted or refused; the Robot keeps nothing of it.
  struct BreakCycles {
    urdf::ModelInterface& m;
    ~BreakCycles() {
      for (auto& kv : m.links_) {
        kv.second->child_links.clear();
        kv.second->child_joints.clear();
      }
    }
  } break_cycles{*model};
  return UrdfConverter::convert(*model, tool, source, base_dir);
}
}  // namespace

Robot Robot::from_urdf_string(const std::string& xml, const std::string& tool, const std::string& source) {
  return parse(xml, tool, source, "");
}

Robot Robot::from_urdf_file(const std::string& path, const std::string& tool) {
  require_regular_file(path, "URDF file");  // before opening: a FIFO would block (issue 16)
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open URDF file (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  // Mesh files in <collision> are relative to the URDF's folder.
  const auto slash = path.find_last_of('/');
  return parse(ss.str(), tool, path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace weldcpp
