// The collision core from C++ (no Python): distances against hand-derived values, the
// margin switch, the allowed-collision list, bad mesh files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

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

// Six joints at one point and one collision element on link6: the base pose places it.
std::string probe_urdf(const std::string& geometry) {
  std::string s = "<robot name='probe'><link name='base_link'/>";
  for (int i = 1; i <= 5; ++i) s += "<link name='link" + std::to_string(i) + "'/>";
  s += "<link name='link6'><collision><geometry>" + geometry + "</geometry></collision></link><link name='weld_tip'/>";
  for (int i = 1; i <= 6; ++i)
    s += "<joint name='j" + std::to_string(i) + "' type='continuous'><parent link='" +
         (i == 1 ? std::string("base_link") : "link" + std::to_string(i - 1)) + "'/><child link='link" +
         std::to_string(i) + "'/><axis xyz='0 0 1'/><limit velocity='1' effort='1'/></joint>";
  s += "<joint name='t' type='fixed'><parent link='link6'/><child link='weld_tip'/></joint></robot>";
  return s;
}

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() << x, y, z;
  return p;
}

CheckResult run(const Scene& scene, const Robot& robot, const Pose& base, CheckRequest request = {}) {
  RobotCollisionModel model(robot);
  weldcpp::CollisionData data(robot, model);
  CheckResult r;
  weldcpp::check(scene, robot, model, data, Vector6d::Zero(), base, request, r);
  return r;
}

TEST(Collision, SphereAboveSlabDistanceAndMarginSwitch) {
  const Robot robot = Robot::from_urdf_string(probe_urdf("<sphere radius='0.05'/>"));
  Scene scene;
  scene.add_box("slab", Eigen::Vector3d(2, 2, 0.1), at(0, 0, -0.05));  // top face z = 0
  CheckRequest exact;
  exact.exact_min_distance = true;
  EXPECT_NEAR(run(scene, robot, at(0.1, 0.2, 0.05 + 0.3), exact).min_distance, 0.3, 1e-9);
  // The margin is 0.01 m: a gap just under it is a collision, just over it is not.
  const CheckResult under = run(scene, robot, at(0, 0, 0.05 + 0.01 - 1e-9));
  ASSERT_FALSE(under.ok);
  ASSERT_EQ(under.pairs.size(), 1u);
  EXPECT_EQ(weldcpp::pair_names(scene, robot, under.pairs[0]), std::make_pair(std::string("link6"), std::string("slab")));
  EXPECT_TRUE(run(scene, robot, at(0, 0, 0.05 + 0.01 + 1e-9)).ok);
}

TEST(Collision, CylinderAgainstCylinderParallel) {
  // Two parallel vertical cylinders whose axes are 0.3 m apart: 0.3 - r1 - r2.
  const Robot robot = Robot::from_urdf_string(probe_urdf("<cylinder radius='0.04' length='0.5'/>"));
  Scene scene;
  scene.add_cylinder("post", 0.1, 1.0, at(0, 0, 0));
  CheckRequest exact;
  exact.exact_min_distance = true;
  EXPECT_NEAR(run(scene, robot, at(0.3, 0, 0.1), exact).min_distance, 0.3 - 0.04 - 0.1, 1e-6);
}

TEST(Collision, ReportFirstOrAll) {
  const Robot robot = Robot::from_urdf_string(probe_urdf("<box size='0.2 0.2 0.2'/>"));
  Scene scene;
  scene.add_box("left", Eigen::Vector3d(0.1, 0.1, 0.1), at(-0.15, 0, 0));
  scene.add_box("right", Eigen::Vector3d(0.1, 0.1, 0.1), at(0.15, 0, 0));
  scene.add_box("far", Eigen::Vector3d(0.1, 0.1, 0.1), at(3, 0, 0));
  EXPECT_EQ(run(scene, robot, Pose::Identity()).pairs.size(), 1u);
  CheckRequest all;
  all.report = Report::All;
  const CheckResult r = run(scene, robot, Pose::Identity(), all);
  ASSERT_EQ(r.pairs.size(), 2u);
  for (const auto& p : r.pairs) EXPECT_NEAR(p.distance, 0.0, 1e-9);  // touching faces
}

TEST(Collision, AllowedListRules) {
  weldcpp::RobotShape a, b;
  a.body = 2;
  b.body = 2;
  EXPECT_TRUE(weldcpp::allowed_self_collision(a, b));  // one rigid body
  b.body = 3;
  EXPECT_TRUE(weldcpp::allowed_self_collision(a, b));  // adjacent
  b.body = 4;
  EXPECT_FALSE(weldcpp::allowed_self_collision(a, b));
  weldcpp::SceneObject floor{"floor", weldcpp::CollisionShape::box(Eigen::Vector3d::Ones()), Pose::Identity(), true, {}};
  weldcpp::RobotShape base, nozzle, torch;
  nozzle.body = torch.body = 6;
  nozzle.nozzle = true;
  EXPECT_TRUE(weldcpp::allowed_scene_collision(base, floor, true));
  EXPECT_FALSE(weldcpp::allowed_scene_collision(base, floor, false));
  EXPECT_TRUE(weldcpp::allowed_scene_collision(nozzle, floor, false));
  EXPECT_FALSE(weldcpp::allowed_scene_collision(torch, floor, true));
  floor.workpiece = false;
  EXPECT_FALSE(weldcpp::allowed_scene_collision(nozzle, floor, false));
}

TEST(Collision, BundledRobotsHaveEveryCollisionElement) {
  for (const char* name : {"puma_like", "ur_like"}) {
    const std::string path = std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf";
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    size_t count = 0;
    for (size_t pos = text.find("<collision>"); pos != std::string::npos; pos = text.find("<collision>", pos + 1))
      ++count;
    const Robot robot = Robot::from_urdf_file(path);
    const RobotCollisionModel model(robot);
    EXPECT_EQ(model.shapes().size(), count) << name;
    // Self pairs: shapes on bodies two or more joints apart.
    size_t pairs = 0;
    for (size_t i = 0; i < model.shapes().size(); ++i)
      for (size_t j = i + 1; j < model.shapes().size(); ++j)
        pairs += std::abs(model.shapes()[i].body - model.shapes()[j].body) >= 2;
    EXPECT_EQ(model.self_pairs().size(), pairs) << name;
  }
}

TEST(Collision, BadMeshFilesThrowNamingThePath) {
  EXPECT_THROW(weldcpp::load_mesh("/nonexistent/part.stl"), std::invalid_argument);
  try {
    weldcpp::load_mesh("/nonexistent/part.stl");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/part.stl"), std::string::npos);
  }
  const std::string garbage = testing::TempDir() + "garbage.stl";
  {
    std::ofstream out(garbage, std::ios::binary);
    out << std::string(80, '\0') << "\xff\xff\xff\x7f" << "not triangles";
  }
  EXPECT_THROW(weldcpp::load_mesh(garbage), std::invalid_argument);
  const std::string ascii = testing::TempDir() + "tri.stl";
  {
    std::ofstream out(ascii);
    out << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
           "endsolid t\n";
  }
  const weldcpp::TriangleMesh m = weldcpp::load_mesh(ascii, Eigen::Vector3d(2, 3, 4));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_FALSE(m.closed);
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  for (const auto& v : m.vertices) hi = hi.cwiseMax(v);
  EXPECT_NEAR(hi.x(), 2.0, 1e-12);
  EXPECT_NEAR(hi.y(), 3.0, 1e-12);
  std::remove(garbage.c_str());
  std::remove(ascii.c_str());
}

TEST(Collision, UnknownMountAndBadMarginThrow) {
  const Robot robot = Robot::from_urdf_string(probe_urdf("<sphere radius='0.05'/>"));
  Scene scene;
  scene.add_box("floor", Eigen::Vector3d(2, 2, 0.1), at(0, 0, -0.05));
  CheckRequest request;
  request.mount = "wall";
  EXPECT_THROW(run(scene, robot, Pose::Identity(), request), std::invalid_argument);
  request.mount = "";
  request.margin = -1.0;
  EXPECT_THROW(run(scene, robot, Pose::Identity(), request), std::invalid_argument);
}

}  // namespace

// CollisionData::witness (the last verdict-only offender, asked first next time) changes
// only the order of the pairs: one workspace carried through a sequence of scenes and bases
// gives, at every step, the verdict of a fresh workspace. The sequence makes the witness
// stale on purpose: the offending object moves away, another object offends, the scene
// loses the object the witness names, and the witness's object becomes the allowed mount.
TEST(Collision, VerdictOnlyWitnessNeverChangesTheVerdict) {
  const Robot robot = Robot::from_urdf_string(probe_urdf("<sphere radius='0.05'/>"));
  RobotCollisionModel model(robot);
  CheckRequest verdict;
  verdict.verdict_only = true;
  Scene two;  // object 0 at the origin, object 1 at x = 1
  two.add_box("near", Eigen::Vector3d(0.1, 0.1, 0.1), at(0, 0, 0));
  two.add_box("far", Eigen::Vector3d(0.1, 0.1, 0.1), at(1, 0, 0));
  Scene far_only;  // one object, at x = 1
  far_only.add_box("far", Eigen::Vector3d(0.1, 0.1, 0.1), at(1, 0, 0));
  Scene none;
  struct Step {
    const Scene* scene;
    Pose base;
    bool ok;
  };
  const std::vector<Step> steps = {
      {&two, at(0, 0, 0.09), false},      // object 0 offends: the witness
      {&two, at(0, 0, 0.5), true},        // the witness is asked first, clears; so does the rest
      {&two, at(1, 0, 0.09), false},      // object 1 offends after the witness cleared
      {&far_only, at(0, 0, 0.5), true},   // the witness (object 1) is out of this scene's range
      {&two, at(0, 0, 0.09), false},
      {&none, at(0, 0, 0.09), true},      // no objects at all
      {&far_only, at(1, 0, 0.09), false},
  };
  weldcpp::CollisionData carried(robot, model);
  for (size_t k = 0; k < steps.size(); ++k) {
    CheckResult r;
    weldcpp::check(*steps[k].scene, robot, model, carried, Vector6d::Zero(), steps[k].base, verdict, r);
    EXPECT_EQ(r.ok, steps[k].ok) << "step " << k;
    EXPECT_EQ(r.ok, run(*steps[k].scene, robot, steps[k].base, verdict).ok) << "step " << k;
  }
}

// A witness on the base's own link against the object it is then mounted on must not be
// asked: the mount is an allowed contact for the base (collision_allowed.cpp).
TEST(Collision, VerdictOnlyWitnessRespectsTheMount) {
  std::string urdf = probe_urdf("<sphere radius='0.05'/>");
  // The sphere on the base link instead of link6.
  urdf.replace(urdf.find("<link name='base_link'/>"), std::string("<link name='base_link'/>").size(),
               "<link name='base_link'><collision><geometry><sphere radius='0.05'/></geometry></collision></link>");
  urdf.replace(urdf.find("<link name='link6'><collision><geometry><sphere radius='0.05'/></geometry></collision></link>"),
               std::string("<link name='link6'><collision><geometry><sphere radius='0.05'/></geometry></collision></link>").size(),
               "<link name='link6'/>");
  const Robot robot = Robot::from_urdf_string(urdf);
  RobotCollisionModel model(robot);
  Scene scene;
  scene.add_box("floor", Eigen::Vector3d(2, 2, 0.1), at(0, 0, -0.05));
  CheckRequest verdict;
  verdict.verdict_only = true;
  weldcpp::CollisionData carried(robot, model);
  CheckResult r;
  weldcpp::check(scene, robot, model, carried, Vector6d::Zero(), at(0, 0, 0.05), verdict, r);
  ASSERT_FALSE(r.ok);  // the floor is not the mount yet: the base touching it offends
  verdict.mount = "floor";
  weldcpp::check(scene, robot, model, carried, Vector6d::Zero(), at(0, 0, 0.05), verdict, r);
  EXPECT_TRUE(r.ok);
}
