// The margin check (design.md: FCL 0.7 has no security_margin): world boxes drop pairs
// farther apart than the margin; a primitive grown by the margin that does not touch the
// other body clears the pair (FCL intersection test); what is left gets FCL's distance
// query cut at the margin, which also gives the distance reported.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "collision/collision_bounds.hpp"
#include "weldcpp/collision/collision.hpp"
#include "weldcpp/model/kinematics.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {
namespace {

// libccd's GJK stops when the distance changes by less than this between iterations. At
// FCL's default 1e-6 the distance between two cylinders is off by up to 1.3e-4 m; at 1e-9
// by less than 1e-7 m (measured against coal at 1e-12 on random cylinder pairs).
constexpr double kGjkTolerance = 1e-9;

// The margin check grows primitives by the margin plus this slack, so that a pair exactly
// at the margin is never missed by the intersection test's own tolerance.
constexpr double kInflateSlack = 1e-6;

// Lower bound of the distance between two bodies: the gap between their boxes.
double box_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// FCL distance between two placed shapes, searched only below `bound`: FCL's traversal
// prunes every bounding-volume pair farther than the result's current min_distance, so
// presetting it to the bound cuts the query at the margin. Returns `bound` when nothing is
// closer. Contact needs care in FCL 0.7 (design.md):
// - a mesh's distance on contact is undefined against a sphere (sphere-triangle leaves it
//   uninitialised: a denormal or anything) and against a mesh: such pairs, when their
//   boxes overlap, are asked for contact first; meshes report 0 when touching (FCL's mesh
//   penetration depth is unreliable). Boxes and cylinders get libccd's -1 on contact;
// - primitives in contact get a negative distance, and FCL's signed distance is garbage for
//   shapes that just touch (a cylinder standing on a box gives minus the box's half
//   diagonal) or aborts: their penetration depth comes from a collision query (none: 0).
double distance_below(const CollisionShape& a, const Pose& pa, const CollisionShape& b, const Pose& pb,
                      double bound, bool boxes_overlap) {
  const bool mesh = a.is_mesh() || b.is_mesh();
  const bool sphere = a.geometry().getNodeType() == fcl::GEOM_SPHERE || b.geometry().getNodeType() == fcl::GEOM_SPHERE;
  if (mesh && (sphere || (a.is_mesh() && b.is_mesh())) && boxes_overlap) {
    fcl::CollisionRequestd request(1, false, 1, false, true, fcl::GST_LIBCCD);
    fcl::CollisionResultd contact;
    if (fcl::collide(&a.geometry(), pa, &b.geometry(), pb, request, contact) > 0) return 0.0;
  }
  // design.md: keep GST_LIBCCD (GST_INDEP with signed distance aborts in Debian's FCL).
  fcl::DistanceRequestd request(false, false, 0.0, 0.0, kGjkTolerance, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  result.min_distance = bound;
  fcl::distance(&a.geometry(), pa, &b.geometry(), pb, request, result);
  const double d = result.min_distance;
  if (d > 0.0) return d;
  if (mesh) return 0.0;
  fcl::CollisionRequestd contact_request(1, true, 1, false, true, fcl::GST_LIBCCD);
  fcl::CollisionResultd contact;
  fcl::collide(&a.geometry(), pa, &b.geometry(), pb, contact_request, contact);
  if (contact.numContacts() == 0) return 0.0;  // touching
  // libccd's MPR depth: a translation that separates the shapes, exact for shallow contact,
  // an upper bound for deep crossings (a cylinder across a thin slab). Signed distance
  // (libccd's EPA) would be exact but fails an assertion in Debian's FCL on folded-arm
  // postures (ComputeVisiblePatch), which aborts the process: not used.
  const double depth = contact.getContact(0).penetration_depth;
  return depth > 0.0 ? -depth : 0.0;
}

// Does the pair touch once a primitive of it is grown by `m`? A sphere of radius r + m, a
// box with half-extents + m, a cylinder with radius + m and half-length + m each contain
// every point within m of the original, so "no contact" proves a distance >= m: the cheap
// intersection test (BV overlap, libccd's GJK intersection) settles most pairs without a
// distance query. Returns true when it cannot tell (two meshes). Measured with
// benchmarks/bench_collision.py (PUMA-like arm, 10,000-triangle pipe, collision-free states
// 1-2 cm from it): 743 us per state with distance queries cut at the margin alone, 297 us
// with this test first; 7.0 -> 2.2 us far from the pipe. FCL's GJKSolver_indep for this
// test was twice as slow as libccd.
bool inflated_contact(const CollisionShape& a, const Pose& pa, const CollisionShape& b, const Pose& pb, double m) {
  const bool grow_a = !a.is_mesh();
  if (!grow_a && b.is_mesh()) return true;
  const CollisionShape& prim = grow_a ? a : b;
  const CollisionShape& other = grow_a ? b : a;
  const Pose& pose_prim = grow_a ? pa : pb;
  const Pose& pose_other = grow_a ? pb : pa;
  fcl::CollisionRequestd request(1, false, 1, false, true, fcl::GST_LIBCCD);
  fcl::CollisionResultd result;
  auto touches = [&](fcl::CollisionGeometryd&& grown) {
    grown.computeLocalAABB();
    return fcl::collide(&grown, pose_prim, &other.geometry(), pose_other, request, result) > 0;
  };
  const auto& g = prim.geometry();
  switch (g.getNodeType()) {
    case fcl::GEOM_SPHERE: return touches(fcl::Sphered(static_cast<const fcl::Sphered&>(g).radius + m));
    case fcl::GEOM_BOX:
      return touches(fcl::Boxd(static_cast<const fcl::Boxd&>(g).side + Eigen::Vector3d::Constant(2.0 * m)));
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      return touches(fcl::Cylinderd(c.radius + m, c.lz + 2.0 * m));
    }
    default: return true;
  }
}

// A body that does not cross a closed mesh's surface is wholly inside or wholly outside
// it: one of its points decides (design.md: FCL's BVH meshes are hollow).
bool inside(const CollisionShape& a, const Pose& pa, const Eigen::AlignedBox3d& box_a, const CollisionShape& b,
            const Pose& pb, const Eigen::AlignedBox3d& box_b) {
  return b.closed() && box_b.contains(box_a) && b.contains(pb.inverse() * (pa * a.interior_point()));
}

struct PairQuery {
  const CheckRequest& request;
  CheckResult& result;
  bool done = false;
  // Of the last pair that offended: an upper bound u of its distance such that its bodies
  // stay within max(0, u + motion) of each other (capsule_bound's `upper`, or the distance).
  double upper = std::numeric_limits<double>::infinity();

  // Checks one pair; sets `done` when the query may stop (first offending pair found).
  // `lower` is set to a proven lower bound of the pair's distance when it is farther than the
  // margin, else to -inf (CollisionData::memo).
  void run(const CollisionShape& a, const Pose& pa, const Eigen::AlignedBox3d& box_a, const CollisionShape& b,
           const Pose& pb, const Eigen::AlignedBox3d& box_b, CollisionPair pair, double& lower) {
    const double margin = request.margin;
    lower = -std::numeric_limits<double>::infinity();
    // Pairs farther than the bound cannot offend nor beat the current minimum.
    const double bound = request.exact_min_distance ? std::max(margin, result.min_distance) : margin;
    // (A body inside a closed mesh has its box inside the mesh's box: a zero gap.)
    const double gap = box_gap(box_a, box_b);
    const bool wholly_inside = inside(a, pa, box_a, b, pb, box_b) || inside(b, pb, box_b, a, pa, box_a);
    if (request.reference) {
      double d = distance_below(a, pa, b, pb, std::numeric_limits<double>::max(), gap == 0.0);
      if (d > 0.0 && wholly_inside) d = -d;
      if (d < bound) offend(pair, d);
      return;
    }
    if (gap >= bound) {
      lower = gap;
      return;
    }
    // The verdict alone (collision_bounds.hpp): a robot primitive whose outer capsule clears
    // the other body by the margin, or grown shapes that do not touch, are farther apart
    // than the margin; for the verdict only, one whose inner capsule comes within the
    // margin offends. (`a` is always the robot's shape.)
    if (!request.exact_min_distance && !wholly_inside) {
      const double clear_at = margin + kInflateSlack;
      const double touch_below = request.verdict_only ? margin - kInflateSlack : 0.0;
      double proven = clear_at, touch_upper = touch_below;
      const Bound bound_test = capsule_bound(a, pa, b, pb, clear_at, touch_below, &proven, &touch_upper);
      if (bound_test == Bound::kClear) {
        lower = proven;
        return;
      }
      if (bound_test == Bound::kTouching) {
        offend(pair, touch_below);
        upper = touch_upper;
        return;
      }
      if (!inflated_contact(a, pa, b, pb, clear_at)) {
        lower = clear_at;
        return;
      }
    }
    double d = distance_below(a, pa, b, pb, bound, gap == 0.0);
    if (d > 0.0 && wholly_inside) {
      // Wholly inside: the signed distance is minus the distance to the surface.
      d = -distance_below(a, pa, b, pb, std::numeric_limits<double>::max(), false);
    }
    if (d >= bound) {
      lower = d;
      return;
    }
    offend(pair, d);
  }

  // Records a pair at distance d (below the bound).
  void offend(CollisionPair pair, double d) {
    const double margin = request.margin;
    pair.distance = d;
    upper = d;
    if (d < result.min_distance) {
      result.min_distance = d;
      result.nearest = pair;
    }
    if (d < margin) {
      result.ok = false;
      // One entry per pair of links (or link and object), at its smallest distance: a
      // link may have several shapes.
      for (auto& p : result.pairs)
        if (p.link == pair.link && p.other_link == pair.other_link && p.object == pair.object) {
          p.distance = std::min(p.distance, d);
          return;
        }
      if (request.report == Report::All || result.pairs.empty()) result.pairs.push_back(pair);
      if (request.report == Report::First && !request.exact_min_distance) done = true;
    }
  }
};

}  // namespace

void CheckResult::clear() {
  ok = true;
  pairs.clear();
  min_distance = std::numeric_limits<double>::infinity();
  nearest = CollisionPair{};
}

CollisionData::CollisionData(const Robot& robot, const RobotCollisionModel& model)
    : robot_data(robot),
      link_poses(robot.links().size()),
      shape_poses(model.shapes().size()),
      shape_aabbs(model.shapes().size()),
      shape_call(model.shapes().size(), 0),
      link_call(robot.links().size(), 0) {}

void check(const Scene& scene, const Robot& robot, const RobotCollisionModel& model, CollisionData& data,
           const Vector6d& q, const Pose& base, const CheckRequest& request, CheckResult& result) {
  require_request(request);  // weldcpp/io/validate.hpp
  if (model.link_count() != robot.links().size() || data.link_poses.size() != robot.links().size())
    throw std::invalid_argument("check: the collision model or workspace was built for another robot");
  const auto& objects = scene.objects();
  int mount = -1;
  if (!request.mount.empty()) {
    mount = scene.object_index(request.mount);
    if (mount < 0) {
      std::string names;
      for (const auto& o : objects) names += (names.empty() ? "" : ", ") + o.name;
      throw std::invalid_argument("mount: the scene has no object named '" + request.mount +
                                  "'; its objects are: " + (names.empty() ? "(none)" : names));
    }
  }
  result.clear();
  const auto& shapes = model.shapes();
  const auto& self_pairs = model.self_pairs();

  // Temporal coherence (CollisionData::memo): started over for another scene (or one with
  // an object added), model or base pose; never for exact distances or the reference path.
  CollisionData::PairMemo& memo = data.memo;
  const bool coherent = !request.exact_min_distance && !request.reference;
  const size_t scene_pairs = shapes.size() * objects.size();
  if (coherent && (memo.scene != scene.stamp() || memo.model != model.stamp() ||
                   memo.lower.size() != scene_pairs + self_pairs.size() || memo.base.matrix() != base.matrix())) {
    memo.scene = scene.stamp();
    memo.model = model.stamp();
    memo.base = base;
    memo.epoch = ++data.epochs;
    memo.lower.assign(scene_pairs + self_pairs.size(), -std::numeric_limits<double>::infinity());
    memo.q.resize(memo.lower.size());
  }
  // The allowed scene pairs of this mount, listed once per scene, model and mount.
  if (data.allowed_for.scene != scene.stamp() || data.allowed_for.model != model.stamp() ||
      data.allowed_for.mount != mount) {
    data.allowed_for = {scene.stamp(), model.stamp(), mount};
    data.allowed.resize(scene_pairs);
    for (size_t s = 0; s < shapes.size(); ++s)
      for (size_t o = 0; o < objects.size(); ++o)
        data.allowed[s * objects.size() + o] = allowed_scene_collision(shapes[s], objects[o], int(o) == mount);
  }
  // A pair proven at least `lower` apart at memo.q, whose bodies have since moved apart or
  // together by at most the joint motion times the motion radii, is still farther than the
  // margin when the rest clears it (with the check's own slack for rounding). NaN (a
  // non-revolute joint's infinite radius times no motion) is never clear.
  const double clear_at = request.margin + kInflateSlack;
  auto still_clear = [&](size_t k, const Vector6d& motion_radius) {
    return memo.lower[k] - (q - memo.q[k]).cwiseAbs().dot(motion_radius) >= clear_at;
  };
  // The forward kinematics once a pair has to be asked, and a link's and a shape's pose
  // (and box) once a pair of it is (CollisionData::shape_call, link_call).
  bool posed = false;
  if (++data.calls == 0) {  // wrapped around: no link or shape is posed by call 1 yet
    std::fill(data.shape_call.begin(), data.shape_call.end(), 0u);
    std::fill(data.link_call.begin(), data.link_call.end(), 0u);
    data.calls = 1;
  }
  const unsigned call = data.calls;
  auto pose_shape = [&](size_t s) {
    if (data.shape_call[s] == call) return;
    data.shape_call[s] = call;
    if (!posed) {
      posed = true;
      joint_frames(robot, data.robot_data, q);
    }
    const size_t link = size_t(shapes[s].link);
    if (data.link_call[link] != call) {
      data.link_call[link] = call;
      data.link_poses[link] = link_pose(robot, data.robot_data, link, base);
    }
    data.shape_poses[s] = data.link_poses[link] * shapes[s].origin;
    data.shape_aabbs[s] = shapes[s].shape.world_aabb(data.shape_poses[s]);
  };
  auto remember = [&](size_t k, double lower) {
    if (!coherent) return;
    memo.lower[k] = lower;
    memo.q[k] = q;
  };

  PairQuery query{request, result};
  auto scene_pair = [&](size_t s, size_t o) {
    const size_t k = s * objects.size() + o;
    if (coherent && still_clear(k, shapes[s].motion_radius)) return;
    pose_shape(s);
    double lower;
    query.run(shapes[s].shape, data.shape_poses[s], data.shape_aabbs[s], objects[o].shape, objects[o].pose,
              objects[o].aabb, CollisionPair{shapes[s].link, -1, int(o)}, lower);
    remember(k, lower);
  };
  auto self_pair = [&](size_t k) {
    if (coherent && still_clear(scene_pairs + k, model.self_pair_motion()[k])) return;
    const auto [a, b] = self_pairs[k];
    pose_shape(size_t(a));
    pose_shape(size_t(b));
    double lower;
    query.run(shapes[size_t(a)].shape, data.shape_poses[size_t(a)], data.shape_aabbs[size_t(a)],
              shapes[size_t(b)].shape, data.shape_poses[size_t(b)], data.shape_aabbs[size_t(b)],
              CollisionPair{shapes[size_t(a)].link, shapes[size_t(b)].link, -1}, lower);
    remember(scene_pairs + k, lower);
  };
  // Verdict only: the last witness first (CollisionData::witness), when it is still a pair
  // the loops below would ask (the scene or the model may differ from the last call's); a
  // witness that no longer offends is skipped there.
  //
  // A witness whose distance was bounded from above (CollisionData::Witness::upper) in this
  // memo's epoch, and whose bodies the joints have since moved by less than the margin less
  // that bound (with the check's slack for rounding), still offends: it is the verdict, at
  // the bound plus the motion, without the forward kinematics (issue 11: most states of the
  // free spin's grid collide, and asking each one cost more than all the rest).
  CollisionData::Witness& w = data.witness;
  bool witness_asked = false;
  if (request.verdict_only && w.shape >= 0) {
    const size_t a = size_t(w.shape), b = size_t(w.other);
    const bool scene_witness = !w.self && a < shapes.size() && b < objects.size() &&
                               !allowed_scene_collision(shapes[a], objects[b], int(b) == mount);
    const bool self_witness = w.self && b < self_pairs.size() && self_pairs[b].first == int(a);
    if (coherent && w.epoch == memo.epoch && (scene_witness || self_witness)) {
      const Vector6d& motion = scene_witness ? shapes[a].motion_radius : model.self_pair_motion()[b];
      const double still = w.upper + (q - w.q).cwiseAbs().dot(motion);
      if (still <= request.margin - kInflateSlack) {
        const CollisionPair pair = scene_witness ? CollisionPair{shapes[a].link, -1, int(b)}
                                                 : CollisionPair{shapes[a].link, shapes[size_t(self_pairs[b].second)].link, -1};
        query.offend(pair, std::max(0.0, still));
        return;
      }
    }
    if (scene_witness) {
      scene_pair(a, b);
      witness_asked = true;
    } else if (self_witness) {
      self_pair(b);
      witness_asked = true;
    }
    if (query.done) {
      if (coherent) {
        w.upper = query.upper;
        w.q = q;
        w.epoch = memo.epoch;
      }
      return;
    }
    w.epoch = 0;  // it no longer offends: its bound is gone
  }
  auto is_witness = [&](bool self, size_t a, size_t b) {
    return witness_asked && w.self == self && size_t(w.shape) == a && size_t(w.other) == b;
  };
  // Robot against the scene, then robot against itself.
  for (size_t s = 0; s < shapes.size() && !query.done; ++s)
    for (size_t o = 0; o < objects.size() && !query.done; ++o) {
      if (data.allowed[s * objects.size() + o] || is_witness(false, s, o)) continue;
      scene_pair(s, o);
      if (query.done) w = {int(s), int(o), false, query.upper, q, coherent ? memo.epoch : 0};
    }
  for (size_t k = 0; k < self_pairs.size() && !query.done; ++k) {
    const int a = self_pairs[k].first;
    if (is_witness(true, size_t(a), k)) continue;
    self_pair(k);
    if (query.done) w = {a, int(k), true, query.upper, q, coherent ? memo.epoch : 0};  // (other: the index in model.self_pairs())
  }
}

ToolBody tool_body(const Robot& robot, const RobotCollisionModel& model) {
  // The poses at q = 0: the last body is rigid, so its shapes keep these relative to the tool.
  RobotData data(robot);
  const Vector6d zero = Vector6d::Zero();
  const Pose tool_inverse = fk(robot, data, zero).inverse();
  joint_frames(robot, data, zero);
  ToolBody out;
  const auto& shapes = model.shapes();
  for (size_t s = 0; s < shapes.size(); ++s)
    if (shapes[s].body == kDof)
      out.shapes.emplace_back(s, tool_inverse * link_pose(robot, data, size_t(shapes[s].link), Pose::Identity()) *
                                     shapes[s].origin);
  return out;
}

bool tool_body_offends(const Scene& scene, const RobotCollisionModel& model, const ToolBody& body,
                       const Pose& tool_in_world, const CheckRequest& request) {
  const auto& objects = scene.objects();
  const int mount = request.mount.empty() ? -1 : scene.object_index(request.mount);
  CheckRequest verdict = request;
  verdict.verdict_only = true;
  verdict.report = Report::First;
  verdict.exact_min_distance = false;
  thread_local CheckResult result;  // one per thread, its capacity reused: no allocation per call
  result.clear();
  for (const auto& [s, in_tool] : body.shapes) {
    const RobotShape& shape = model.shapes()[s];
    const Pose pose = tool_in_world * in_tool;
    const Eigen::AlignedBox3d box = shape.shape.world_aabb(pose);
    for (size_t o = 0; o < objects.size(); ++o) {
      if (allowed_scene_collision(shape, objects[o], int(o) == mount)) continue;
      PairQuery query{verdict, result};
      double lower;
      query.run(shape.shape, pose, box, objects[o].shape, objects[o].pose, objects[o].aabb,
                CollisionPair{shape.link, -1, int(o)}, lower);
      if (query.done && query.upper < request.margin - 1e-9) return true;
    }
  }
  return false;
}

std::pair<std::string, std::string> pair_names(const Scene& scene, const Robot& robot, const CollisionPair& pair) {
  const auto& links = robot.links();
  if (pair.link < 0 || size_t(pair.link) >= links.size()) return {"", ""};
  const std::string& a = links[pair.link].name;
  if (pair.other_link >= 0 && size_t(pair.other_link) < links.size()) return {a, links[pair.other_link].name};
  if (pair.object >= 0 && size_t(pair.object) < scene.objects().size()) return {a, scene.objects()[pair.object].name};
  return {a, ""};
}

}  // namespace weldcpp
