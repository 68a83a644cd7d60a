// The bounds in front of FCL (cpp/src/collision_bounds.cpp) between two primitives, against
// FCL's own distance (libccd's GJK at a 1e-9 tolerance): a pair the bounds call clear is at
// least clear_at apart, one they call touching is closer than touch_below. Random spheres,
// cylinders and boxes in random poses near each other, many of them end to end or side by
// side, where the capsules alone cannot decide and the separating axes must.
#include <gtest/gtest.h>

#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <random>

#include "../src/collision_bounds.hpp"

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

}  // namespace
