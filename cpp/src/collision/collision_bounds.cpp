// Capsule bounds for the margin check (collision_bounds.hpp).
#include "collision/collision_bounds.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "collision/segment_triangle.hpp"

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

// A primitive seen from the other body's frame, for separating axes: its centre, its axes
// (columns) and its shape's extents.
struct Placed {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;
  int type = 0;  // fcl::GEOM_SPHERE, GEOM_CYLINDER or GEOM_BOX
  double radius = 0.0, half_length = 0.0;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

bool placed(const fcl::CollisionGeometryd& g, const Pose& pose, Placed& out) {
  out.centre = pose.translation();
  out.axes = pose.linear();
  out.type = g.getNodeType();
  switch (out.type) {
    case fcl::GEOM_SPHERE: out.radius = static_cast<const fcl::Sphered&>(g).radius; return true;
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      out.radius = c.radius;
      out.half_length = 0.5 * c.lz;
      return true;
    }
    case fcl::GEOM_BOX: out.half = 0.5 * static_cast<const fcl::Boxd&>(g).side; return true;
    default: return false;
  }
}

// Half the width of the primitive's projection on the unit vector u (its support).
double half_width(const Placed& p, const Eigen::Vector3d& u) {
  switch (p.type) {
    case fcl::GEOM_SPHERE: return p.radius;
    case fcl::GEOM_CYLINDER: {
      const double along = std::abs(u.dot(p.axes.col(2)));
      return p.half_length * along + p.radius * std::sqrt(std::max(0.0, 1.0 - along * along));
    }
    default: return (p.axes.transpose() * u).cwiseAbs().dot(p.half);
  }
}

// Alternating projections (below) stop after this many steps, or once a step shortens the
// squared gap by less than 2 %: they converge linearly, fast unless the bodies meet at a
// grazing angle.
constexpr int kProjectionSteps = 12;
constexpr double kProjectionStall = 0.98;

// The point of the primitive nearest to x (x itself when inside).
Eigen::Vector3d nearest_point(const Placed& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d local = p.axes.transpose() * (x - p.centre);
  Eigen::Vector3d near = local;
  switch (p.type) {
    case fcl::GEOM_SPHERE: {
      const double n = local.norm();
      if (n > p.radius) near = local * (p.radius / n);
      break;
    }
    case fcl::GEOM_CYLINDER: {
      near.z() = std::clamp(local.z(), -p.half_length, p.half_length);
      const double rho = local.head<2>().norm();
      if (rho > p.radius) near.head<2>() *= p.radius / rho;
      break;
    }
    default: near = local.cwiseMax(-p.half).cwiseMin(p.half);
  }
  return p.centre + p.axes * near;
}

// Touching, for the verdict only: alternating projections between the two convex bodies,
// from the nearest point of b's core segment to a's. Each step gives a point x of a and a
// point y of b, so |x - y| bounds their distance from above, and the bound only decreases
// (it converges to the distance). A few steps prove most pairs in contact or within the
// margin, which the inner capsules miss (a cylinder's flat end against another's side).
bool touching(const Placed& a, const Placed& b, Eigen::Vector3d y, double touch_below) {
  double last = std::numeric_limits<double>::infinity();
  for (int step = 0; step < kProjectionSteps; ++step) {
    const Eigen::Vector3d x = nearest_point(a, y);
    y = nearest_point(b, x);
    const double d2 = (x - y).squaredNorm();
    if (d2 < touch_below * touch_below) return true;
    if (d2 > kProjectionStall * last) return false;  // converged above touch_below
    last = d2;
  }
  return false;
}

// Separating axes: two convex bodies whose projections on a unit vector are `clear_at`
// apart are at least that far apart (the projection shortens every distance). Tried: the
// axes of both bodies, their cross products (the 15 axes of the box-box test), and the
// direction between the nearest points of their core segments (exact for side by side
// cylinders). It clears what capsules cannot, for two cylinders end to end or a cylinder
// beside a box: before it, such self pairs went to libccd's GJK (issue 11 profile).
// `gap` is set to the separation found (>= clear_at) when it returns true.
bool separated(const Placed& a, const Placed& b, const Eigen::Vector3d& core_a0, const Eigen::Vector3d& core_a1,
               const Eigen::Vector3d& core_b0, const Eigen::Vector3d& core_b1, double clear_at, double& gap) {
  const Eigen::Vector3d d = b.centre - a.centre;
  auto apart = [&](const Eigen::Vector3d& axis) {
    const double n2 = axis.squaredNorm();
    if (n2 < 1e-12) return false;
    const Eigen::Vector3d u = axis / std::sqrt(n2);
    gap = std::abs(u.dot(d)) - half_width(a, u) - half_width(b, u);
    return gap >= clear_at;
  };
  Eigen::Vector3d pa, pb;
  closest_points_segment_segment(core_a0, core_a1, core_b0, core_b1, pa, pb);
  if (apart(pb - pa)) return true;
  // A sphere's or cylinder's own axes: z only (a sphere has none that help).
  const int na = a.type == fcl::GEOM_BOX ? 3 : a.type == fcl::GEOM_CYLINDER ? 1 : 0;
  const int nb = b.type == fcl::GEOM_BOX ? 3 : b.type == fcl::GEOM_CYLINDER ? 1 : 0;
  auto axis_of = [](const Placed& p, int n, int i) { return p.axes.col(n == 1 ? 2 : i); };
  for (int i = 0; i < na; ++i)
    if (apart(axis_of(a, na, i))) return true;
  for (int j = 0; j < nb; ++j)
    if (apart(axis_of(b, nb, j))) return true;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j)
      if (apart(axis_of(a, na, i).cross(axis_of(b, nb, j)))) return true;
  return false;
}

// Against one triangle abc of a mesh: alternating projections between the primitive and
// the triangle (as in touching above) give a point x of the primitive and y of the
// triangle, |x - y| bounding the distance from above; the separating axes of a convex body
// and a triangle (its normal, the body's axes, their cross products with the edges, and
// y - x) bound it from below. Returns kClear, kTouching (only when touch_below > 0) or
// kUnknown.
Bound versus_triangle(const Placed& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      double clear_at, double touch_below) {
  Eigen::Vector3d y = closest_point_on_triangle(p.centre, a, b, c), x = p.centre;
  double last = std::numeric_limits<double>::infinity();
  for (int step = 0; step < kProjectionSteps; ++step) {
    x = nearest_point(p, y);
    y = closest_point_on_triangle(x, a, b, c);
    const double d2 = (x - y).squaredNorm();
    if (d2 < touch_below * touch_below) return Bound::kTouching;
    if (d2 > kProjectionStall * last) break;
    last = d2;
  }
  auto apart = [&](const Eigen::Vector3d& axis) {
    const double n2 = axis.squaredNorm();
    if (n2 < 1e-12) return false;
    const Eigen::Vector3d u = axis / std::sqrt(n2);
    const double centre = u.dot(p.centre), w = half_width(p, u);
    const double ta = u.dot(a), tb = u.dot(b), tc = u.dot(c);
    const double lo = std::min({ta, tb, tc}), hi = std::max({ta, tb, tc});
    return std::max(lo - (centre + w), (centre - w) - hi) >= clear_at;
  };
  if (apart(y - x) || apart((b - a).cross(c - a))) return Bound::kClear;
  const int n = p.type == fcl::GEOM_BOX ? 3 : p.type == fcl::GEOM_CYLINDER ? 1 : 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d e = p.axes.col(n == 1 ? 2 : i);
    if (apart(e) || apart(e.cross(b - a)) || apart(e.cross(c - b)) || apart(e.cross(a - c))) return Bound::kClear;
  }
  return Bound::kUnknown;
}

// The segment q0q1 against the box of half-extents `extent` centred on the origin (both in
// the box's frame), on the separating axes that the box-to-box gap above misses: the
// segment's direction crossed with each of the box's axes. The whole segment projects to one
// point on such an axis, so the gap there is the distance between the segment's line and the
// box's slab, a lower bound of their distance (a projection shortens every distance). For a
// link that crosses a long sliver of a mesh at an angle, the segment's own box in the node's
// frame is wide, and these axes hold the common perpendicular. Returns the largest squared
// gap (0 when none separates).
double skew_gap2(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, const Eigen::Vector3d& extent) {
  const Eigen::Vector3d d = q1 - q0;
  const Eigen::Vector3d axes[3] = {{0.0, d.z(), -d.y()}, {-d.z(), 0.0, d.x()}, {d.y(), -d.x(), 0.0}};
  double best = 0.0;
  for (const Eigen::Vector3d& u : axes) {
    const double n2 = u.squaredNorm();
    if (n2 < 1e-18) continue;  // the segment runs along this axis of the box: the box gap holds it
    const double gap = std::abs(u.dot(q0)) - u.cwiseAbs().dot(extent);
    if (gap > 0.0) best = std::max(best, gap * gap / n2);
  }
  return best;
}

// Deep enough for any BVH of a few million triangles built by FCL's median split; a deeper
// tree only makes the bound give up (false), never answer wrong.
constexpr int kStackDepth = 96;

// Capsules already in the mesh's frame, against its BVH.
// With kClear, `lower` is the smallest lower bound over what the traversal cleared: the
// pruned nodes' and leaves' gaps less the outer radius, or clear_at for a leaf that only the
// cylinder or triangle tests cleared.
// With kTouching, `upper` is set as capsule_bound's: from the inner capsule to the touching
// triangle.
Bound versus_mesh(const fcl::BVHModel<fcl::OBBRSSd>& bvh, const Placed& prim, const Capsule& outer,
                  const Capsule& inner, double clear_at, double touch_below, double& lower, double& upper) {
  const Eigen::Vector3d &p0 = outer.p0, &p1 = outer.p1, &i0 = inner.p0, &i1 = inner.p1;
  const bool prove_touching = touch_below > 0.0;
  const Eigen::Vector3d axis = outer.cylinder ? (p1 - p0).normalized() : Eigen::Vector3d::Zero();
  const double reach2 = (outer.radius + clear_at) * (outer.radius + clear_at);
  const double inner_reach2 = (inner.radius + touch_below) * (inner.radius + touch_below);

  Bound verdict = Bound::kClear;
  double nearest_gap2 = std::numeric_limits<double>::infinity();  // of the outer segment
  bool weak_leaf = false;                                          // a leaf cleared at clear_at only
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
    double node_gap2 = gap.squaredNorm();
    if (node_gap2 < reach2) node_gap2 = std::max(node_gap2, skew_gap2(q0, q1, obb.extent));
    if (node_gap2 >= reach2) {
      nearest_gap2 = std::min(nearest_gap2, node_gap2);
      continue;
    }
    if (node.isLeaf()) {
      const fcl::Triangle& t = bvh.tri_indices[node.primitiveId()];
      const Eigen::Vector3d &a = bvh.vertices[t[0]], &b = bvh.vertices[t[1]], &c = bvh.vertices[t[2]];
      const double leaf_gap2 = segment_triangle_distance2(p0, p1, a, b, c);
      if (leaf_gap2 >= reach2) {
        nearest_gap2 = std::min(nearest_gap2, leaf_gap2);
        continue;
      }
      weak_leaf = true;  // cleared below (or not at all), at clear_at
      // A capsule's round ends reach past a cylinder's flat ones: the cylinder grown by
      // clear_at (axis and radius, a solid that holds every point within clear_at of it,
      // as in inflated_contact) decides exactly.
      if (outer.cylinder && !triangle_meets_cylinder(a, b, c, p0 - clear_at * axis, p1 + clear_at * axis,
                                                     outer.radius + clear_at))
        continue;
      // Touching: the points within touch_below of a cylinder hold the cylinder grown by as
      // much in radius, and the one grown by as much in length; those of other shapes hold
      // their inner capsule so grown.
      auto touched = [&] {
        upper = std::min(touch_below, std::sqrt(segment_triangle_distance2(i0, i1, a, b, c)) - inner.radius);
        return Bound::kTouching;
      };
      if (prove_touching &&
          (outer.cylinder ? triangle_meets_cylinder(a, b, c, p0, p1, outer.radius + touch_below) ||
                                triangle_meets_cylinder(a, b, c, p0 - touch_below * axis, p1 + touch_below * axis,
                                                        outer.radius)
                          : segment_triangle_distance2(i0, i1, a, b, c) < inner_reach2))
        return touched();
      // What is left (a cylinder's rim, a box's edges and corners): the triangle alone.
      const Bound leaf = versus_triangle(prim, a, b, c, clear_at, touch_below);
      if (leaf == Bound::kClear) continue;
      if (leaf == Bound::kTouching) return touched();
      if (!prove_touching) return Bound::kUnknown;
      verdict = Bound::kUnknown;
      continue;
    }
    if (top + 2 > kStackDepth) return Bound::kUnknown;
    stack[top++] = node.rightChild();
    stack[top++] = node.leftChild();
  }
  lower = std::sqrt(nearest_gap2) - outer.radius;  // >= clear_at (every gap2 >= reach2)
  if (weak_leaf) lower = std::min(lower, clear_at);
  return verdict;
}

}  // namespace

Bound capsule_bound(const CollisionShape& prim, const Pose& pose_prim, const CollisionShape& other,
                    const Pose& pose_other, double clear_at, double touch_below, double* lower, double* upper) {
  double unused, unused_upper;
  double& proven = lower ? *lower : unused;
  double& touch_upper = upper ? *upper : unused_upper;
  touch_upper = touch_below;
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
  if (other.is_mesh()) {
    Placed placed_prim;
    placed(prim.geometry(), to_other, placed_prim);
    return versus_mesh(static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(g), placed_prim, outer, inner, clear_at,
                       touch_below, proven, touch_upper);
  }
  // Primitive against primitive: the outer capsule against the other's box or outer
  // capsule clears; the inner ones prove touching (verdict only); separating axes clear
  // what the capsules could not.
  Capsule other_outer, other_inner;
  if (g.getNodeType() == fcl::GEOM_BOX) {
    // Outer: the gap between the segment's box and the box bounds the segment's distance
    // from below. Inner: a point's distance to a box is exact; the inner segment's ends and
    // middle bound its distance from above.
    const Eigen::Vector3d half = 0.5 * static_cast<const fcl::Boxd&>(g).side;
    const Eigen::Vector3d gap =
        (outer.p0.cwiseMin(outer.p1) - half).cwiseMax(-half - outer.p0.cwiseMax(outer.p1)).cwiseMax(0.0);
    proven = gap.norm() - outer.radius;
    if (proven >= clear_at) return Bound::kClear;
    if (prove_touching) {
      auto point_gap = [&](const Eigen::Vector3d& p) { return (p.cwiseAbs() - half).cwiseMax(0.0).norm(); };
      const double d = std::min({point_gap(inner.p0), point_gap(inner.p1), point_gap(0.5 * (inner.p0 + inner.p1))});
      if (d < inner.radius + touch_below) {
        touch_upper = std::min(touch_below, d - inner.radius);
        return Bound::kTouching;
      }
    }
    other_outer.p0 = other_outer.p1 = Eigen::Vector3d::Zero();  // a box's core, for the axes: its centre
  } else {
    if (!capsules(g, other_outer, other_inner)) return Bound::kUnknown;
    const double reach = outer.radius + other_outer.radius + clear_at;
    const double d2 = segment_segment_distance2(outer.p0, outer.p1, other_outer.p0, other_outer.p1);
    if (d2 >= reach * reach) {
      proven = std::sqrt(d2) - outer.radius - other_outer.radius;
      return Bound::kClear;
    }
    if (prove_touching) {
      const double inner_reach = inner.radius + other_inner.radius + touch_below;
      const double inner_d2 = segment_segment_distance2(inner.p0, inner.p1, other_inner.p0, other_inner.p1);
      if (inner_d2 < inner_reach * inner_reach) {
        touch_upper = std::min(touch_below, std::sqrt(inner_d2) - inner.radius - other_inner.radius);
        return Bound::kTouching;
      }
    }
  }
  Placed a, b;
  if (!placed(prim.geometry(), to_other, a) || !placed(g, Pose::Identity(), b)) return Bound::kUnknown;
  if (separated(a, b, outer.p0, outer.p1, other_outer.p0, other_outer.p1, clear_at, proven)) return Bound::kClear;
  if (prove_touching) {
    Eigen::Vector3d on_a, on_b;
    closest_points_segment_segment(outer.p0, outer.p1, other_outer.p0, other_outer.p1, on_a, on_b);
    if (touching(a, b, on_b, touch_below)) return Bound::kTouching;
  }
  return Bound::kUnknown;
}

}  // namespace weldcpp
