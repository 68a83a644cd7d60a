// The bounds in front of FCL (cpp/src/collision/collision_bounds.cpp) between two primitives, against
// FCL's own distance (libccd's GJK at a 1e-9 tolerance): a pair the bounds call clear is at
// least clear_at apart, one they call touching is closer than touch_below. Random spheres,
// cylinders and boxes in random poses near each other, many of them end to end or side by
// side, where the capsules alone cannot decide and the separating axes must.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <random>

#include "../src/collision/collision_bounds.hpp"

namespace {

using weldcpp::Bound;
using weldcpp::CollisionShape;
using weldcpp::Pose;

double fcl_distance(const CollisionShape& a, const Pose& pa, const CollisionShape& b, const Pose& pb) {
  fcl::DistanceRequestd request(false, false, 0.0, 0.0, 1e-9, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  fcl::distance(&a.geometry(), pa, &b.geometry(), pb, request, result);
  return result.min_distance;
}

CollisionShape random_shape(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.02, 0.3);
  switch (rng() % 3) {
    case 0: return CollisionShape::sphere(size(rng) / 2);
    case 1: return CollisionShape::cylinder(size(rng) / 3, size(rng) * 2);
    default: return CollisionShape::box(Eigen::Vector3d(size(rng), size(rng), size(rng)));
  }
}

Pose random_pose(std::mt19937& rng, double spread) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-spread, spread);
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  // One in three nearly aligned with the identity: end-to-end and side-by-side pairs.
  if (rng() % 3 == 0) p.linear() = Eigen::AngleAxisd(0.05 * n(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation() << u(rng), u(rng), u(rng);
  return p;
}

// The answers of the bounds, each checked against FCL's distance d as it is counted.
struct Tally {
  double clear_at, touch_below;
  int clear = 0, touching = 0, unknown = 0, clear_near = 0;

  // Non-fatal checks (gtest's ASSERT cannot return a value): the pair's number in the message.
  void add(Bound verdict, double d, double touch, int k) {
    if (verdict == Bound::kClear) {
      EXPECT_GE(d, clear_at - 1e-7) << "pair " << k;
      ++clear;
      clear_near += d < 0.05;
    } else if (verdict == Bound::kTouching) {
      EXPECT_GT(touch, 0.0) << "pair " << k;  // touching is proven only when asked
      EXPECT_LT(d, touch_below + 1e-7) << "pair " << k;
      ++touching;
    } else {
      ++unknown;
    }
  }
};

TEST(CollisionBounds, PrimitivePairsAgreeWithFcl) {
  std::mt19937 rng(11);
  const double clear_at = 0.01 + 1e-6, touch_below = 0.01 - 1e-6;
  Tally t{clear_at, touch_below};
  for (int k = 0; k < 20000; ++k) {
    const CollisionShape a = random_shape(rng), b = random_shape(rng);
    const Pose pa = random_pose(rng, 0.3), pb = random_pose(rng, 0.3);
    t.add(weldcpp::capsule_bound(a, pa, b, pb, clear_at, touch_below), fcl_distance(a, pa, b, pb), touch_below, k);
  }
  const int clear = t.clear, touching = t.touching, unknown = t.unknown, clear_near = t.clear_near;
  // The draws exercise every answer, and clear pairs close to the margin (the separating
  // axes' work: capsules cannot clear a pair a few centimetres apart end to end).
  EXPECT_GT(clear, 2000);
  EXPECT_GT(clear_near, 500);
  EXPECT_GT(unknown, 20);
  // Capsules alone: 17012 clear, 1762 touching, 1226 undecided. The separating axes clear
  // 718 more, the alternating projections prove 463 more touching.
  EXPECT_GT(touching, 2000);
  EXPECT_LT(unknown, 200);
  std::printf("clear %d (of which within 5 cm: %d), touching %d, unknown %d\n", clear, clear_near, touching, unknown);
}

// A primitive against a small open mesh (a fan of random triangles around a point): the
// leaves' tests (segment-triangle, the grown cylinders, and for what they leave, the
// alternating projections and separating axes of versus_triangle) against FCL's
// mesh-primitive distance.
TEST(CollisionBounds, PrimitiveAgainstMeshAgreesWithFcl) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  const double clear_at = 0.01 + 1e-6, touch_below = 0.01 - 1e-6;
  Tally t{clear_at, touch_below};
  for (int k = 0; k < 3000; ++k) {
    auto mesh = std::make_shared<weldcpp::TriangleMesh>();
    mesh->vertices.emplace_back(0, 0, 0);
    for (int v = 0; v < 6; ++v) mesh->vertices.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    for (int t = 1; t <= 5; ++t) mesh->triangles.emplace_back(0, t, t + 1);
    const CollisionShape m = CollisionShape::mesh(mesh), a = random_shape(rng);
    const Pose pa = random_pose(rng, 0.3);
    for (const double touch : {0.0, touch_below})  // the full check and the verdict only
      t.add(weldcpp::capsule_bound(a, pa, m, Pose::Identity(), clear_at, touch), fcl_distance(a, pa, m, Pose::Identity()),
            touch, k);
  }
  const int clear = t.clear, touching = t.touching, unknown = t.unknown;
  EXPECT_GT(clear, 1000);
  EXPECT_GT(touching, 200);
  EXPECT_GT(unknown, 20);
  // Without versus_triangle: 5176 clear, 279 touching, 545 undecided.
  EXPECT_LT(unknown, 400);
  std::printf("mesh: clear %d, touching %d, unknown %d\n", clear, touching, unknown);
}

// The largest distance of a point of the shape from its frame's origin.
double extent(const CollisionShape& s) {
  const auto& g = s.geometry();
  if (g.getNodeType() == fcl::GEOM_SPHERE) return static_cast<const fcl::Sphered&>(g).radius;
  if (g.getNodeType() == fcl::GEOM_CYLINDER) {
    const auto& c = static_cast<const fcl::Cylinderd&>(g);
    return std::hypot(c.radius, 0.5 * c.lz);
  }
  return 0.5 * static_cast<const fcl::Boxd&>(g).side.norm();
}

// A primitive near a pipe tessellated as an STL export does (benchmarks/bench_collision.py's
// "sliver" style): each wall triangle runs the whole 0.8 m length and is under 1 cm wide, so
// a link crossing it at an angle is pruned by the separating axes of skew_gap2 (the
// segment's box in a sliver's frame is wide). The verdicts, and the proven lower bound kept
// by the memo, against FCL's mesh-primitive distance, from 0 to 5 cm off the wall.
TEST(CollisionBounds, PrimitiveNearSliversAgreesWithFcl) {
  std::mt19937 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto mesh = std::make_shared<weldcpp::TriangleMesh>();
  const int sections = 120;
  for (int i = 0; i < sections; ++i) {
    const double th = 2 * M_PI * i / sections;
    mesh->vertices.emplace_back(0.15 * std::cos(th), 0.15 * std::sin(th), -0.4);
    mesh->vertices.emplace_back(0.15 * std::cos(th), 0.15 * std::sin(th), 0.4);
  }
  for (int i = 0; i < sections; ++i) {
    const int j = (i + 1) % sections;
    mesh->triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    mesh->triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
  }
  const CollisionShape pipe = CollisionShape::mesh(mesh);
  const double clear_at = 0.01 + 1e-6, touch_below = 0.01 - 1e-6;
  Tally t{clear_at, touch_below};
  int lower_checked = 0, clear_near = 0;
  for (int k = 0; k < 3000; ++k) {
    const CollisionShape a = random_shape(rng);
    // Its origin off the wall by its own extent and up to 5 cm more, along a random normal.
    const double th = 2 * M_PI * unit(rng), z = 0.7 * (unit(rng) - 0.5);
    const double off = 0.15 + extent(a) * unit(rng) + 0.05 * unit(rng);
    Pose pa = Pose::Identity();
    pa.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    pa.translation() << off * std::cos(th), off * std::sin(th), z;
    const double d = fcl_distance(a, pa, pipe, Pose::Identity());
    for (const double touch : {0.0, touch_below}) {
      double lower = -1.0;
      const Bound verdict = weldcpp::capsule_bound(a, pa, pipe, Pose::Identity(), clear_at, touch, &lower);
      t.add(verdict, d, touch, k);
      if (verdict != Bound::kClear) continue;
      EXPECT_GE(lower, clear_at) << "pair " << k;
      EXPECT_LE(lower, d + 1e-7) << "pair " << k;
      ++lower_checked;
      clear_near += d < 0.03;
    }
  }
  EXPECT_GT(lower_checked, 1000);
  EXPECT_GT(clear_near, 300);  // cleared within 2 cm of the margin
  EXPECT_GT(t.touching, 200);
  std::printf("slivers: clear %d (within 3 cm: %d), touching %d, unknown %d\n", t.clear, clear_near, t.touching,
              t.unknown);
}

// capsule_bound's `upper` with kTouching (CollisionData::Witness keeps it): FCL's distance
// is at most max(0, u), and stays under touch_below after a random rigid motion of the
// primitive that moves none of its points by touch_below - u or more (a translation and a
// turn about its origin, their displacements added). Against primitives and meshes; most
// bounds are below zero (a ball of the inner capsule reaches into the other body), which is
// what lets the witness skip queries.
TEST(CollisionBounds, TouchingUpperBoundsHoldUnderMotion) {
  std::mt19937 rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0), u(-0.15, 0.15);
  const double clear_at = 0.01 + 1e-6, touch_below = 0.01 - 1e-6;
  int touching = 0, deep = 0;
  for (int k = 0; k < 20000; ++k) {
    const CollisionShape a = random_shape(rng);
    CollisionShape b = random_shape(rng);
    if (k % 4 == 0) {  // a fan of triangles, as in PrimitiveAgainstMeshAgreesWithFcl
      auto mesh = std::make_shared<weldcpp::TriangleMesh>();
      mesh->vertices.emplace_back(0, 0, 0);
      for (int v = 0; v < 6; ++v) mesh->vertices.emplace_back(u(rng), u(rng), 0.3 * u(rng));
      for (int t = 1; t <= 5; ++t) mesh->triangles.emplace_back(0, t, t + 1);
      b = CollisionShape::mesh(mesh);
    }
    const Pose pa = random_pose(rng, 0.3), pb = k % 4 == 0 ? Pose::Identity() : random_pose(rng, 0.3);
    double upper = 1e9;
    if (weldcpp::capsule_bound(a, pa, b, pb, clear_at, touch_below, nullptr, &upper) != Bound::kTouching) continue;
    ++touching;
    deep += upper < 0.0;
    ASSERT_LE(upper, touch_below) << "pair " << k;
    EXPECT_LE(fcl_distance(a, pa, b, pb), std::max(0.0, upper) + 1e-7) << "pair " << k;
    // A motion of at most 0.999 (touch_below - upper), split at random between the two.
    const double budget = 0.999 * (touch_below - upper), share = unit(rng);
    const Eigen::Vector3d t = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * share * budget;
    const double angle = (1 - share) * budget / extent(a);
    Pose moved = pa;
    moved.linear() = pa.linear() * Eigen::AngleAxisd(angle, Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
    moved.translation() += t;
    EXPECT_LT(fcl_distance(a, moved, b, pb), touch_below + 1e-7) << "pair " << k << ", moved by " << budget;
  }
  EXPECT_GT(touching, 1000);
  EXPECT_GT(deep, touching / 2);
  std::printf("touching %d, with a bound below zero %d\n", touching, deep);
}

}  // namespace
