#pragma once
// Collision checking with FCL 0.7 (design.md): the robot's bodies from the URDF's
// <collision> elements, placed by FK, against each other and against a scene of CAD meshes
// (loaded with assimp) and primitives, with a margin (spec/robots.md: 0.01 m).
//
// Model / Data split (design.md): a Scene and a RobotCollisionModel are built once (meshes
// loaded and their bounding-volume hierarchies built once), then `check` runs for any number
// of joint configurations and base placements with a per-thread CollisionData.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "weldcpp/model/kinematics.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace weldcpp {

// A number never returned before in this process (Scene::stamp, RobotCollisionModel::stamp).
std::uint64_t next_stamp();

// A triangle mesh in metres, vertices shared between triangles.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  // Every edge is shared by exactly two triangles: the mesh bounds a volume, and a body
  // wholly inside it is a collision (FCL's BVH meshes are hollow, design.md).
  bool closed = false;
};

// Loads every mesh of a CAD file with assimp (STL ASCII/binary, OBJ, PLY, glTF/GLB,
// Collada, ...), node transforms applied. Collada keeps its declared unit (<unit meter=>)
// and up axis (its up axis becomes the world's +z); `scale` then multiplies each axis
// (STL has no unit: the URDF's or the caller's scale says it). Throws std::invalid_argument
// naming the path for a missing, unreadable, unsupported or corrupt file, or one without
// triangles.
TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// A collision geometry in FCL form, immutable and shared (meshes: a BVH of OBBRSS, built
// once; OBBRSS lets FCL query a moved mesh without copying it).
class CollisionShape {
 public:
  static CollisionShape box(const Eigen::Vector3d& size);
  static CollisionShape cylinder(double radius, double length);  // along local z, centred
  static CollisionShape sphere(double radius);
  static CollisionShape mesh(std::shared_ptr<const TriangleMesh> mesh);

  const fcl::CollisionGeometry<double>& geometry() const { return *geometry_; }
  bool is_mesh() const { return mesh_ != nullptr; }
  // Closed meshes only: is `p` (in the shape's frame) inside the volume? (winding number)
  bool contains(const Eigen::Vector3d& p) const;
  bool closed() const { return mesh_ && mesh_->closed; }
  // A point of the body, in the shape's frame (inside a primitive, on a mesh).
  Eigen::Vector3d interior_point() const;
  const TriangleMesh* triangle_mesh() const { return mesh_.get(); }
  // Bounding box of the shape in `pose` (tight for primitives).
  Eigen::AlignedBox3d world_aabb(const Pose& pose) const;

 private:
  std::shared_ptr<const fcl::CollisionGeometry<double>> geometry_;
  std::shared_ptr<const TriangleMesh> mesh_;
};

// An environment object: a named, placed shape. `workpiece` objects are the parts being
// welded, which the nozzle tip may touch (spec/robots.md); fixtures and obstacles are not.
struct SceneObject {
  std::string name;
  CollisionShape shape;
  Pose pose = Pose::Identity();
  bool workpiece = true;
  Eigen::AlignedBox3d aabb;  // in the world, computed once
};

// The static environment. Objects are named uniquely; meshes loaded from the same file with
// the same scale share one BVH.
class Scene {
 public:
  int add_mesh(const std::string& name, const std::string& path, const Pose& pose = Pose::Identity(),
               const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(), bool workpiece = true);
  int add_box(const std::string& name, const Eigen::Vector3d& size, const Pose& pose, bool workpiece = true);
  int add_cylinder(const std::string& name, double radius, double length, const Pose& pose, bool workpiece = true);
  int add_sphere(const std::string& name, double radius, const Pose& pose, bool workpiece = true);
  int add(const std::string& name, CollisionShape shape, const Pose& pose, bool workpiece = true);

  const std::vector<SceneObject>& objects() const { return objects_; }
  int object_index(const std::string& name) const;  // -1 if absent; a hash look-up
  // Unique in the process to these contents: a new one with every object added (so that a
  // workspace's memo, CollisionData::PairMemo, never outlives what it was proven on).
  std::uint64_t stamp() const { return stamp_; }

 private:
  std::vector<SceneObject> objects_;
  // Issue 30: name -> index. A linear search per add made loading 100,000 objects take
  // 95 s (quadratic); the checks look the mount up by name on every call, too.
  std::unordered_map<std::string, int> index_;
  std::uint64_t stamp_ = next_stamp();
  // Meshes loaded, by file and scale (x, y, z): one look-up per add_mesh (issue 30).
  std::map<std::pair<std::string, std::array<double, 3>>, CollisionShape> mesh_cache_;
};

// One collision element of the robot, in FCL form.
struct RobotShape {
  int link = 0;    // index into Robot::links()
  int body = 0;    // rigid body: the movable joint the link hangs on (0 = base)
  bool nozzle = false;
  Pose origin = Pose::Identity();  // in the link frame
  CollisionShape shape;
  // Temporal coherence (CollisionData::memo): turning joint j (1..6) by dq moves no point of
  // this shape by more than |dq| * motion_radius[j - 1] (metres per radian, 0 for the joints
  // after its body). +inf where a joint is not revolute (no bound, no coherence).
  Vector6d motion_radius = Vector6d::Zero();
};

// The robot's collision bodies, built once per Robot (mesh files loaded once). Links joined
// by fixed joints form one rigid body (link6, flange, torch, nozzle, camera).
class RobotCollisionModel {
 public:
  // `nozzle_link` names the link that is the nozzle's last 0.03 m (spec/robots.md).
  explicit RobotCollisionModel(const Robot& robot, const std::string& nozzle_link = "nozzle");
  const std::vector<RobotShape>& shapes() const { return shapes_; }
  // Pairs of shapes of the robot that are checked against each other.
  const std::vector<std::pair<int, int>>& self_pairs() const { return self_pairs_; }
  // Per self pair: the joints between its two bodies move one relative to the other by at
  // most sum_j |dq_j| * weight_j (the joints before both move them together, rigidly).
  const std::vector<Vector6d>& self_pair_motion() const { return self_pair_motion_; }
  size_t link_count() const { return link_count_; }
  std::uint64_t stamp() const { return stamp_; }  // as Scene::stamp

 private:
  std::uint64_t stamp_ = next_stamp();
  std::vector<RobotShape> shapes_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<Vector6d> self_pair_motion_;
  size_t link_count_ = 0;
};

// spec/robots.md "Collision geometry": the allowed-collision list, in one place
// (cpp/src/collision/collision_allowed.cpp). A pair for which these return true is never checked.
bool allowed_self_collision(const RobotShape& a, const RobotShape& b);
bool allowed_scene_collision(const RobotShape& s, const SceneObject& object, bool is_mount);

enum class Report { First, All };

// What `check` looks for (FCL's Request/Result style).
struct CheckRequest {
  // A pair closer than `margin` (metres) is a collision (spec/robots.md: 0.01 m).
  double margin = 0.01;
  // First: stop at the first offending pair. All: every offending pair.
  Report report = Report::First;
  // Also compute the exact minimum distance over every checked pair, and its pair (slower:
  // no pair can be skipped for being farther than the margin).
  bool exact_min_distance = false;
  // Only `ok` matters: an offending pair may be recorded with an upper bound of its
  // distance (below the margin) instead of FCL's exact distance (the free spin's search
  // asks this; what it reports is checked again without it).
  bool verdict_only = false;
  // The plain path the fast one is tested against: every pair goes to FCL's distance query
  // with no cut-off, none is skipped by a box, bound or intersection test (slow; tests only).
  // The free spin's search and the tracks then also compute the holding torques and the
  // singularity distances at every state (SearchMemo's bounds unused).
  bool reference = false;
  // The scene object the base is mounted on (the base may touch it); "" for none.
  std::string mount;
};

// A pair of bodies: a robot link against another link (self collision) or a scene object.
struct CollisionPair {
  int link = -1;        // index into Robot::links()
  int other_link = -1;  // self collision: the other link, else -1
  int object = -1;      // scene collision: index into Scene::objects(), else -1
  // Signed distance in metres: > 0 apart, <= 0 touching or penetrating (minus libccd's MPR
  // penetration depth for primitives: exact when shallow, an upper bound when deep; 0 for a
  // mesh surface crossed, whose depth FCL does not give reliably; minus the distance to the
  // surface for a body wholly inside a closed mesh).
  double distance = std::numeric_limits<double>::infinity();
};

struct CheckResult {
  bool ok = true;                    // nothing within the margin
  std::vector<CollisionPair> pairs;  // offending pairs (closer than the margin)
  // The smallest distance found: exact with exact_min_distance; otherwise the smallest
  // offending distance, or +inf when nothing is within the margin.
  double min_distance = std::numeric_limits<double>::infinity();
  CollisionPair nearest;  // the pair of min_distance (link -1 if none)
  void clear();
};

// Per-thread workspace: link poses and the robot shapes' world poses and boxes.
class CollisionData {
 public:
  CollisionData(const Robot& robot, const RobotCollisionModel& model);
  RobotData robot_data;
  std::vector<Pose> link_poses;
  std::vector<Pose> shape_poses;
  std::vector<Eigen::AlignedBox3d> shape_aabbs;
  // Which call of `check` last computed each shape's pose and box, and each link's pose
  // (`calls` counts them; a shape is posed only when a pair of it is asked).
  std::vector<unsigned> shape_call, link_call;
  unsigned calls = 0;
  // allowed_scene_collision of each (shape, object) pair, for one scene, model and mount.
  std::vector<char> allowed;
  struct {
    std::uint64_t scene = 0, model = 0;
    int mount = -1;
  } allowed_for;
  // The pair that last proved a verdict-only query colliding (robot shape and scene object,
  // or robot shape and the index of its pair in RobotCollisionModel::self_pairs(); -1:
  // none). Consecutive queries of a search are near each other in
  // joint space, so that pair is asked first: only the order of the pairs changes, never
  // the verdict (issue 11, temporal coherence). When the query that found it also bounded
  // the pair's distance from above (capsule_bound's `upper`, or FCL's distance), the bound
  // and the joint angles it holds at are kept: while the joints have moved the pair's bodies
  // by less than the margin less that bound (RobotShape::motion_radius), the pair still
  // offends and is not asked again (valid for the memo's epoch below).
  struct Witness {
    int shape = -1, other = -1;
    bool self = false;
    double upper = std::numeric_limits<double>::infinity();
    Vector6d q = Vector6d::Zero();
    std::uint64_t epoch = 0;  // PairMemo::epoch the bound holds in; 0: none
  } witness;
  // Temporal coherence (issue 11, conservative advancement as in FCL): per pair, a proven
  // lower bound of its distance at the joint angles it was last asked at. A pair whose
  // bound, less how far the joints have since moved its bodies (RobotShape::motion_radius),
  // still clears the margin cannot offend, and is not asked again; when no pair needs
  // asking, not even the forward kinematics run. Valid for one scene, model and base pose:
  // `check` starts over when any of them changes. Not used for exact distances or the
  // reference path. A caller may keep several memos and swap them in (the free spin keeps
  // one per spin and posture label, each with its witness): each start over takes a new
  // epoch from `epochs`, so that a witness never holds in another memo's epoch.
  struct PairMemo {
    std::uint64_t scene = 0, model = 0;  // their stamps
    std::uint64_t epoch = 0;             // this start over's number (Witness::epoch); 0: none
    Pose base = Pose::Identity();
    std::vector<double> lower;      // scene pairs (shape * objects + object), then self pairs
    std::vector<Vector6d> q;        // the joint angles each bound holds at
  } memo;
  std::uint64_t epochs = 0;  // the last epoch given out
};

// Is anything of the robot at joint angles q, with its base at `base` in the world, within
// request.margin of the scene or of another body of the robot? Fills `result` (its
// capacity is reused). Throws std::invalid_argument for a non-finite q, a negative margin or
// an unknown mount name.
void check(const Scene& scene, const Robot& robot, const RobotCollisionModel& model, CollisionData& data,
           const Vector6d& q, const Pose& base, const CheckRequest& request, CheckResult& result);

// Names of the two sides of a pair ("link2", "link4" or "link6", "floor").
std::pair<std::string, std::string> pair_names(const Scene& scene, const Robot& robot, const CollisionPair& pair);

// The robot's last body (the links the last joint moves, with everything fixed to them: the
// flange, the torch, its nozzle and camera): its shapes and their poses in the tool frame.
// Where they are depends on the tool's pose alone, not on the joint angles.
struct ToolBody {
  std::vector<std::pair<size_t, Pose>> shapes;  // index into RobotCollisionModel::shapes(), pose in the tool frame
};
ToolBody tool_body(const Robot& robot, const RobotCollisionModel& model);

// Whether a shape of the tool body, the tool frame at `tool_in_world`, is within
// request.margin of a scene object it may not touch (the allowed-collision list), by the
// verdict-only logic of check() and by more than 1e-9 m, so that check() could not find the
// pair clear at any joint angles that put the tool there. The free spin of a general arm
// solves no IK where it does (evaluation_free_spin.cpp).
bool tool_body_offends(const Scene& scene, const RobotCollisionModel& model, const ToolBody& body,
                       const Pose& tool_in_world, const CheckRequest& request);

}  // namespace weldcpp
