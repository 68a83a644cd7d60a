// The closed-form segment-triangle distance (cpp/src/collision/segment_triangle.cpp) behind the
// capsule bound of the margin check, against two oracles: a dense sampling of both sets
// (the closed form must never exceed it: the bound's soundness), and FCL's own
// capsule-triangle distance (libccd's GJK, an independent iterative method).
#include <gtest/gtest.h>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <random>

#include "../src/collision/segment_triangle.hpp"

namespace {

using Eigen::Vector3d;

// The least distance between points sampled on the segment (n + 1 points) and on the
// triangle (a barycentric grid of step 1/n).
double sampled_distance(const Vector3d& p0, const Vector3d& p1, const Vector3d& a, const Vector3d& b,
                        const Vector3d& c, int n) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i) {
    const Vector3d p = p0 + (p1 - p0) * (double(i) / n);
    for (int j = 0; j <= n; ++j)
      for (int k = 0; j + k <= n; ++k) {
        const Vector3d t = a + (b - a) * (double(j) / n) + (c - a) * (double(k) / n);
        best = std::min(best, (p - t).norm());
      }
  }
  return best;
}

Vector3d random_point(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vector3d(u(rng), u(rng), u(rng));
}

TEST(SegmentTriangle, HandDerivedCases) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Crossing the triangle's interior: 0.
  EXPECT_EQ(weldcpp::segment_triangle_distance2(Vector3d(0.2, 0.2, -1), Vector3d(0.2, 0.2, 1), a, b, c), 0.0);
  // Parallel to the plane, 0.3 above the interior.
  EXPECT_NEAR(std::sqrt(weldcpp::segment_triangle_distance2(Vector3d(0.1, 0.1, 0.3), Vector3d(0.3, 0.2, 0.3), a,
                                                           b, c)),
              0.3, 1e-15);
  // Through the plane outside the triangle, beside the hypotenuse: the distance to it.
  EXPECT_NEAR(std::sqrt(weldcpp::segment_triangle_distance2(Vector3d(1, 1, -1), Vector3d(1, 1, 1), a, b, c)),
              std::sqrt(0.5), 1e-15);
  // A point: the point-triangle distance, here to vertex b.
  EXPECT_NEAR(std::sqrt(weldcpp::segment_triangle_distance2(Vector3d(2, 0, 0), Vector3d(2, 0, 0), a, b, c)), 1.0,
              1e-15);
  // A degenerate (zero-area) triangle is its edges.
  EXPECT_NEAR(std::sqrt(weldcpp::segment_triangle_distance2(Vector3d(0.5, 1, 0), Vector3d(0.5, 1, 2), a, b,
                                                           Vector3d(2, 0, 0))),
              1.0, 1e-15);
}

TEST(SegmentTriangle, NeverAboveASampledDistanceAndCloseToIt) {
  std::mt19937 rng(11);
  const int n = 40;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const Vector3d p0 = random_point(rng, 1.5), p1 = trial % 10 == 0 ? p0 : random_point(rng, 1.5);
    const double d = std::sqrt(weldcpp::segment_triangle_distance2(p0, p1, a, b, c));
    const double sampled = sampled_distance(p0, p1, a, b, c, n);
    EXPECT_LE(d, sampled + 1e-12) << "trial " << trial;
    // The grid's points are within half a cell of any point of the sets.
    const double cell = ((p1 - p0).norm() + (b - a).norm() + (c - a).norm()) / n;
    EXPECT_GE(d, sampled - cell) << "trial " << trial;
  }
}

TEST(SegmentTriangle, AgreesWithFclCapsuleTriangle) {
  std::mt19937 rng(12);
  const double r = 0.05;
  fcl::DistanceRequestd request(false, false, 0.0, 0.0, 1e-12, fcl::GST_LIBCCD);
  int compared = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vector3d a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const Vector3d mid = random_point(rng, 1.5), axis = random_point(rng, 1).normalized();
    const double half = 0.3;
    const double d = std::sqrt(weldcpp::segment_triangle_distance2(mid - half * axis, mid + half * axis, a, b, c));
    if (d < 2 * r) continue;  // FCL's distance is meaningless on contact (design.md)
    fcl::Capsuled capsule(r, 2 * half);
    // A one-triangle mesh: FCL runs libccd's capsule-triangle GJK at its leaf.
    fcl::BVHModel<fcl::OBBRSSd> triangle;
    triangle.beginModel(1, 3);
    triangle.addTriangle(a, b, c);
    triangle.endModel();
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = mid;
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
    fcl::DistanceResultd result;
    fcl::distance(&capsule, pose, &triangle, fcl::Transform3d::Identity(), request, result);
    EXPECT_NEAR(d - r, result.min_distance, 1e-6) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

// One triangle as an FCL mesh: FCL's shape-mesh queries run libccd at its leaf.
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> one_triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  m->beginModel(1, 3);
  m->addTriangle(a, b, c);
  m->endModel();
  return m;
}

TEST(TriangleCylinder, AgreesWithFclAwayFromContact) {
  // The oracle: FCL's cylinder-triangle collision (libccd GJK) and, to tell which cases are
  // too close to the surface to judge, its distance.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> len(0.02, 0.6), rad(0.01, 0.2);
  int meets = 0, misses = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vector3d a = random_point(rng, 0.5), b = random_point(rng, 0.5), c = random_point(rng, 0.5);
    const Vector3d mid = random_point(rng, 0.5), axis = random_point(rng, 1).normalized();
    const double half = 0.5 * len(rng), r = rad(rng);
    fcl::Cylinderd cylinder(r, 2 * half);
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = mid;
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis).toRotationMatrix();
    auto tri = one_triangle(a, b, c);
    fcl::CollisionRequestd creq(1, false, 1, false, true, fcl::GST_LIBCCD);
    fcl::CollisionResultd cres;
    const bool fcl_meets = fcl::collide(&cylinder, pose, tri.get(), fcl::Transform3d::Identity(), creq, cres) > 0;
    fcl::DistanceRequestd dreq(false, false, 0.0, 0.0, 1e-12, fcl::GST_LIBCCD);
    fcl::DistanceResultd dres;
    fcl::distance(&cylinder, pose, tri.get(), fcl::Transform3d::Identity(), dreq, dres);
    if (!fcl_meets && dres.min_distance < 1e-6) continue;  // at the surface: either answer
    const bool ours = weldcpp::triangle_meets_cylinder(a, b, c, mid - half * axis, mid + half * axis, r);
    if (fcl_meets) {
      // FCL's contact can be a tolerance away from the surface: ours must agree unless the
      // capsule of the axis says the triangle is barely within reach.
      const double axis_distance =
          std::sqrt(weldcpp::segment_triangle_distance2(mid - half * axis, mid + half * axis, a, b, c));
      if (axis_distance > r - 1e-6 && !ours) continue;
    }
    EXPECT_EQ(ours, fcl_meets) << "trial " << trial << ", FCL distance " << dres.min_distance;
    (ours ? meets : misses)++;
  }
  EXPECT_GT(meets, 300);
  EXPECT_GT(misses, 300);
}

}  // namespace
