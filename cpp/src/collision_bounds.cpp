// Capsule bounds for the margin check (collision_bounds.hpp).
#include "collision_bounds.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>

#include "segment_triangle.hpp"

namespace weldcpp {
namespace {

// A capsule: the points within `radius` of the segment p0p1 (in the primitive's frame).
struct Capsule {
  Eigen::Vector3d p0, p1;
  double radius = 0.0;
  bool cylinder = false;  // the outer capsule of a cylinder: p0p1 is its axis, radius its radius
};

// Capsules along a principal axis, `outer` holding the primitive and `inner` held by it:
// - a sphere is a capsule of zero length (both);
// - a cylinder of radius r and half-length h: outer, its axis with radius r; inner, radius
//   min(r, h) on the axis shortened by that radius at each end;
// - a box of half-extents a >= b >= c (any order of axes): outer, the longest axis with the
//   half-diagonal of the cross section as radius; inner, radius c on that axis shortened by
//   c at each end.
// Returns false for other shapes.
bool capsules(const fcl::CollisionGeometryd& g, Capsule& outer, Capsule& inner) {
  auto along = [](int axis, double half, double radius) {
    Capsule c;
    c.p1 = Eigen::Vector3d::Zero();
    c.p1[axis] = half;
    c.p0 = -c.p1;
    c.radius = radius;
    return c;
  };
  switch (g.getNodeType()) {
    case fcl::GEOM_SPHERE:
      outer = inner = along(2, 0.0, static_cast<const fcl::Sphered&>(g).radius);
      return true;
    case fcl::GEOM_CYLINDER: {
      const auto& cyl = static_cast<const fcl::Cylinderd&>(g);
      const double h = 0.5 * cyl.lz, rho = std::min(cyl.radius, h);
      outer = along(2, h, cyl.radius);
      outer.cylinder = true;
      inner = along(2, h - rho, rho);
      return true;
    }
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d half = 0.5 * static_cast<const fcl::Boxd&>(g).side;
      int k = 0;
      half.maxCoeff(&k);
      Eigen::Vector3d cross = half;
      cross[k] = 0.0;
      const double c = std::min(half[(k + 1) % 3], half[(k + 2) % 3]);
      outer = along(k, half[k], cross.norm());
      inner = along(k, half[k] - c, c);
      return true;
    }
    default: return false;
  }
}

// Deep enough for any BVH of a few million triangles built by FCL's median split; a deeper
// tree only makes the bound give up (false), never answer wrong.
constexpr int kStackDepth = 96;

// Capsules already in the mesh's frame, against its BVH.
Bound versus_mesh(const fcl::BVHModel<fcl::OBBRSSd>& bvh, const Capsule& outer, const Capsule& inner,
                  double clear_at, double touch_below) {
  const Eigen::Vector3d &p0 = outer.p0, &p1 = outer.p1, &i0 = inner.p0, &i1 = inner.p1;
  const bool prove_touching = touch_below > 0.0;
  const Eigen::Vector3d axis = outer.cylinder ? (p1 - p0).normalized() : Eigen::Vector3d::Zero();
  const double reach2 = (outer.radius + clear_at) * (outer.radius + clear_at);
  const double inner_reach2 = (inner.radius + touch_below) * (inner.radius + touch_below);

  Bound verdict = Bound::kClear;
  int stack[kStackDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const fcl::BVNode<fcl::OBBRSSd>& node = bvh.getBV(stack[--top]);
    // The outer segment's box in the node's OBB frame: its gap to the OBB bounds the
    // distance from any point of the segment to anything in the node from below (the inner
    // capsule lies within the outer one: a node the outer clears, the inner clears too).
    const fcl::OBBd& obb = node.bv.obb;
    const Eigen::Vector3d q0 = obb.axis.transpose() * (p0 - obb.To);
    const Eigen::Vector3d q1 = obb.axis.transpose() * (p1 - obb.To);
    const Eigen::Vector3d gap =
        (q0.cwiseMin(q1) - obb.extent).cwiseMax(-obb.extent - q0.cwiseMax(q1)).cwiseMax(0.0);
    if (gap.squaredNorm() >= reach2) continue;
    if (node.isLeaf()) {
      const fcl::Triangle& t = bvh.tri_indices[node.primitiveId()];
      const Eigen::Vector3d &a = bvh.vertices[t[0]], &b = bvh.vertices[t[1]], &c = bvh.vertices[t[2]];
      if (segment_triangle_distance2(p0, p1, a, b, c) >= reach2) continue;
      // A capsule's round ends reach past a cylinder's flat ones: the cylinder grown by
      // clear_at (axis and radius, a solid that holds every point within clear_at of it,
      // as in inflated_contact) decides exactly.
      if (outer.cylinder && !triangle_meets_cylinder(a, b, c, p0 - clear_at * axis, p1 + clear_at * axis,
                                                     outer.radius + clear_at))
        continue;
      if (!prove_touching) return Bound::kUnknown;
      // Touching: the points within touch_below of a cylinder hold the cylinder grown by as
      // much in radius, and the one grown by as much in length; those of other shapes hold
      // their inner capsule so grown. (What is left undecided is a cylinder's rim.)
      if (outer.cylinder ? triangle_meets_cylinder(a, b, c, p0, p1, outer.radius + touch_below) ||
                               triangle_meets_cylinder(a, b, c, p0 - touch_below * axis, p1 + touch_below * axis,
                                                       outer.radius)
                         : segment_triangle_distance2(i0, i1, a, b, c) < inner_reach2)
        return Bound::kTouching;
      verdict = Bound::kUnknown;
      continue;
    }
    if (top + 2 > kStackDepth) return Bound::kUnknown;
    stack[top++] = node.rightChild();
    stack[top++] = node.leftChild();
  }
  return verdict;
}

}  // namespace

Bound capsule_bound(const CollisionShape& prim, const Pose& pose_prim, const CollisionShape& other,
                    const Pose& pose_other, double clear_at, double touch_below) {
  Capsule outer, inner;
  if (prim.is_mesh() || !capsules(prim.geometry(), outer, inner)) return Bound::kUnknown;
  // Both capsules in the other body's frame.
  const Pose to_other = pose_other.inverse() * pose_prim;
  for (Capsule* c : {&outer, &inner}) {
    c->p0 = to_other * c->p0;
    c->p1 = to_other * c->p1;
  }
  const bool prove_touching = touch_below > 0.0;
  const auto& g = other.geometry();
  if (other.is_mesh())
    return versus_mesh(static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(g), outer, inner, clear_at, touch_below);
  if (g.getNodeType() == fcl::GEOM_BOX) {
    // Outer: the gap between the segment's box and the box bounds the segment's distance
    // from below. Inner: a point's distance to a box is exact; the inner segment's ends and
    // middle bound its distance from above.
    const Eigen::Vector3d half = 0.5 * static_cast<const fcl::Boxd&>(g).side;
    const Eigen::Vector3d gap =
        (outer.p0.cwiseMin(outer.p1) - half).cwiseMax(-half - outer.p0.cwiseMax(outer.p1)).cwiseMax(0.0);
    if (gap.norm() >= outer.radius + clear_at) return Bound::kClear;
    if (!prove_touching) return Bound::kUnknown;
    auto point_gap = [&](const Eigen::Vector3d& p) { return (p.cwiseAbs() - half).cwiseMax(0.0).norm(); };
    const double d = std::min({point_gap(inner.p0), point_gap(inner.p1), point_gap(0.5 * (inner.p0 + inner.p1))});
    return d < inner.radius + touch_below ? Bound::kTouching : Bound::kUnknown;
  }
  Capsule other_outer, other_inner;
  if (!capsules(g, other_outer, other_inner)) return Bound::kUnknown;
  const double reach = outer.radius + other_outer.radius + clear_at;
  if (segment_segment_distance2(outer.p0, outer.p1, other_outer.p0, other_outer.p1) >= reach * reach)
    return Bound::kClear;
  if (!prove_touching) return Bound::kUnknown;
  const double inner_reach = inner.radius + other_inner.radius + touch_below;
  return segment_segment_distance2(inner.p0, inner.p1, other_inner.p0, other_inner.p1) < inner_reach * inner_reach
             ? Bound::kTouching
             : Bound::kUnknown;
}

}  // namespace weldcpp
