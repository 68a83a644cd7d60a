// Temporal coherence of the margin check (CollisionData::memo, issue 11): the motion radii
// against the forward kinematics, and a carried workspace against a fresh one per query.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "weldcpp/collision/collision.hpp"

namespace {

using weldcpp::CheckRequest;
using weldcpp::CheckResult;
using weldcpp::Pose;
using weldcpp::Report;
using weldcpp::Robot;
using weldcpp::RobotCollisionModel;
using weldcpp::Scene;
using weldcpp::Vector6d;

Robot bundled(const std::string& name) {
  return Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf", "contact_tip");
}

// Points of a robot shape in its own frame, whose motion the radii must bound: a box's
// corners, a cylinder's rims (32 points each), a sphere's six poles, a mesh's vertices.
std::vector<Eigen::Vector3d> points_of(const weldcpp::CollisionShape& shape) {
  std::vector<Eigen::Vector3d> out;
  if (const auto* mesh = shape.triangle_mesh()) return mesh->vertices;
  const auto& g = shape.geometry();
  switch (g.getNodeType()) {
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d h = 0.5 * static_cast<const fcl::Boxd&>(g).side;
      for (int i = 0; i < 8; ++i)
        out.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
      break;
    }
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      for (int i = 0; i < 32; ++i) {
        const double a = 2 * M_PI * i / 32;
        for (double z : {-0.5 * c.lz, 0.5 * c.lz}) out.emplace_back(c.radius * std::cos(a), c.radius * std::sin(a), z);
      }
      break;
    }
    case fcl::GEOM_SPHERE: {
      const double r = static_cast<const fcl::Sphered&>(g).radius;
      for (int k = 0; k < 3; ++k)
        for (double sign : {-1.0, 1.0}) out.push_back(sign * r * Eigen::Vector3d::Unit(k));
      break;
    }
    default: break;
  }
  return out;
}

// Each point of each shape moves, from q0 to q1, by at most sum_j |q1_j - q0_j| * radius_j
// (forward kinematics by KDL at both ends, the straight line between them sampled too:
// the bound holds for every point of the way). Across joint steps of 1 mrad to 1 rad.
TEST(Coherence, MotionRadiiBoundEveryPointsMotion) {
  std::mt19937 gen(1101);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1.0, 1.0);
  for (const char* name : {"ur_like", "puma_like"}) {
    const Robot robot = bundled(name);
    const RobotCollisionModel model(robot);
    weldcpp::RobotData data(robot);
    std::vector<Pose> at0(robot.links().size()), at1(robot.links().size());
    double tightest = 0.0;  // the largest motion / bound seen
    int moving = 0;
    for (int trial = 0; trial < 300; ++trial) {
      Vector6d q0, dq;
      for (int j = 0; j < 6; ++j) q0[j] = angle(gen), dq[j] = unit(gen);
      dq *= std::pow(10.0, -3.0 + 3.0 * (trial % 4) / 3.0);
      for (double t : {0.25, 0.5, 1.0}) {
        weldcpp::link_poses(robot, data, q0, Pose::Identity(), at0.data());
        weldcpp::link_poses(robot, data, q0 + t * dq, Pose::Identity(), at1.data());
        for (const auto& shape : model.shapes()) {
          const double bound = (t * dq).cwiseAbs().dot(shape.motion_radius);
          ASSERT_TRUE(std::isfinite(bound)) << name << " link " << shape.link;
          for (const auto& p : points_of(shape.shape)) {
            const Eigen::Vector3d a = at0[size_t(shape.link)] * shape.origin * p;
            const Eigen::Vector3d b = at1[size_t(shape.link)] * shape.origin * p;
            const double moved = (b - a).norm();
            EXPECT_LE(moved, bound * (1 + 1e-12) + 1e-15) << name << " link " << shape.link << " trial " << trial;
            if (bound > 0) {
              tightest = std::max(tightest, moved / bound);
              ++moving;
            }
          }
        }
      }
    }
    EXPECT_GT(moving, 1000) << name;
    // Not a vacuous bound: some point moves by at least half of it.
    EXPECT_GT(tightest, 0.5) << name;
  }
}

// The base link's shapes never move with the joints.
TEST(Coherence, BaseShapesHaveNoMotionRadius) {
  const Robot robot = bundled("ur_like");
  const RobotCollisionModel model(robot);
  int base_shapes = 0;
  for (const auto& shape : model.shapes())
    if (shape.body == 0) {
      EXPECT_EQ(shape.motion_radius.norm(), 0.0);
      ++base_shapes;
    }
  EXPECT_GT(base_shapes, 0);
}

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() << x, y, z;
  return p;
}

bool same(const CheckResult& a, const CheckResult& b, bool distances) {
  if (a.ok != b.ok || a.pairs.size() != b.pairs.size()) return false;
  for (size_t i = 0; i < a.pairs.size(); ++i) {
    const auto &x = a.pairs[i], &y = b.pairs[i];
    if (x.link != y.link || x.other_link != y.other_link || x.object != y.object) return false;
    if (distances && x.distance != y.distance) return false;
  }
  return !distances || a.min_distance == b.min_distance;
}

// A workspace carried along random walks of the joints (small steps, with jumps, a base
// moved and an object added half-way) gives exactly what a fresh workspace gives at every
// step: verdicts, pairs and distances (Report First and All), and verdicts only. And the
// memo is used: it ends holding bounds that clear pairs by more than the margin.
TEST(Coherence, CarriedWorkspaceEqualsAFreshOne) {
  std::mt19937 gen(1102);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), step(-0.03, 0.03), coin(0.0, 1.0);
  for (const char* name : {"ur_like", "puma_like"}) {
    const Robot robot = bundled(name);
    const RobotCollisionModel model(robot);
    CheckRequest all, first, verdict;
    all.report = Report::All;
    all.mount = first.mount = verdict.mount = "floor";
    verdict.verdict_only = true;
    for (const CheckRequest* request : {&all, &first, &verdict}) {
      Scene scene;
      scene.add_box("floor", Eigen::Vector3d(4, 4, 0.1), at(0, 0, -0.05));
      scene.add_box("wall", Eigen::Vector3d(0.1, 4, 2), at(0.55, 0, 1.0), false);
      scene.add_cylinder("post", 0.05, 1.0, at(-0.1, 0.45, 0.5));
      weldcpp::CollisionData carried(robot, model);
      Pose base = Pose::Identity();
      // The walk jumps now and then to random joint angles or back to `home`.
      const Vector6d home = (Vector6d() << 0.0, -1.2, 1.2, 0.0, 0.8, 0.0).finished();
      Vector6d q = home;
      int offending = 0, clear = 0, kept = 0;
      for (int k = 0; k < 1500; ++k) {
        const double c = coin(gen);
        if (c < 0.01) {
          for (int j = 0; j < 6; ++j) q[j] = angle(gen);
        } else if (c < 0.03) {
          q = home;
        } else {
          for (int j = 0; j < 6; ++j) q[j] += step(gen) + 0.02 * (home[j] - q[j]);  // pulled home
        }
        if (k == 700) base = at(0.05, -0.02, 0.0);
        if (k == 1100) scene.add_sphere("ball", 0.1, at(0.3, 0.3, 0.6));
        CheckResult got, want;
        weldcpp::check(scene, robot, model, carried, q, base, *request, got);
        weldcpp::CollisionData fresh(robot, model);
        weldcpp::check(scene, robot, model, fresh, q, base, *request, want);
        if (request->verdict_only) {
          ASSERT_EQ(got.ok, want.ok) << name << " step " << k;
          // The verdict from the witness's kept bound, not a query (its anchor is elsewhere).
          kept += !got.ok && carried.witness.epoch != 0 && carried.witness.q != q;
        } else {
          ASSERT_TRUE(same(got, want, true)) << name << " step " << k;
        }
        (got.ok ? clear : offending) += 1;
      }
      // (Both robots' bodies sit within a few cm of each other or the floor in most
      // postures: clear steps are the fewer.)
      EXPECT_GT(offending, 100) << name;
      EXPECT_GT(clear, 30) << name;
      int far = 0;
      for (double lower : carried.memo.lower) far += lower > request->margin + 0.05;
      EXPECT_GT(far, 5) << name;
      if (request->verdict_only) {
        std::printf("%s: %d of %d offending steps proven by the witness's kept bound\n", name, kept, offending);
        EXPECT_GT(kept, 500) << name;
      }
    }
  }
}

}  // namespace
