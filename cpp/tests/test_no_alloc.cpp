// design.md: the hot path does not allocate. malloc/calloc/realloc are interposed (glibc)
// and operator new goes through malloc, so every heap allocation of KDL, Eigen or ours
// inside the measured region is counted.
#include <gtest/gtest.h>

#include <cstdlib>

#include "weldcpp/collision/collision.hpp"
#include "weldcpp/model/dynamics.hpp"
#include "weldcpp/ik/ik.hpp"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

extern "C" void* malloc(size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t s) {
  if (counting) ++allocations;
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, size_t n) {
  if (counting) ++allocations;
  return __libc_realloc(p, n);
}

using namespace weldcpp;

TEST(NoAlloc, CounterSeesAllocations) {
  // The counter itself works: a dynamic Eigen vector and a KDL JntArray allocate.
  counting = true;
  allocations = 0;
  Eigen::VectorXd v = Eigen::VectorXd::Random(100);
  KDL::JntArray a(7);
  counting = false;
  EXPECT_GE(allocations, 2);
  EXPECT_TRUE(std::isfinite(v.sum() + a(3)));
}

TEST(NoAlloc, FkJacobianGravityLinkPoses) {
  for (const char* name : {"puma_like", "ur_like"}) {
    const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf");
    RobotData data(robot);
    std::vector<Pose> links(robot.links().size());
    Pose wall = Pose::Identity();
    wall.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    Vector6d q = Vector6d::Constant(0.3);
    gravity_torques(robot, data, q, wall);  // first call at a new base builds the solver
    double sink = 0;
    counting = true;
    allocations = 0;
    for (int k = 0; k < 100; ++k) {
      q[k % 6] += 0.01;
      sink += fk(robot, data, q).translation().x();
      sink += jacobian(robot, data, q)(0, 0);
      sink += gravity_torques(robot, data, q, wall)[1];
      link_poses(robot, data, q, wall, links.data());
      sink += links.back().translation().z();
    }
    counting = false;
    EXPECT_EQ(allocations, 0) << name;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(NoAlloc, InverseDynamics) {
  // issue 15: the RNE solver at one base, and the accelerations of a path into a vector
  // that already has its size.
  for (const char* name : {"puma_like", "ur_like"}) {
    const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf");
    RobotData data(robot);
    Pose wall = Pose::Identity();
    wall.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    Vector6d q = Vector6d::Constant(0.3), qd = Vector6d::Constant(0.2), qdd = Vector6d::Constant(-0.4);
    inverse_dynamics(robot, data, q, qd, qdd, wall);  // first call at a new base builds the solver
    std::vector<Vector6d> path(50), acc(50);
    std::vector<double> t(50);
    for (size_t i = 0; i < path.size(); ++i) {
      t[i] = 0.1 * double(i);
      path[i] = Vector6d::Constant(0.01 * double(i * i));
    }
    double sink = 0;
    counting = true;
    allocations = 0;
    for (int k = 0; k < 100; ++k) {
      q[k % 6] += 0.01;
      qd[(k + 1) % 6] -= 0.02;
      qdd[(k + 2) % 6] += 0.03;
      sink += inverse_dynamics(robot, data, q, qd, qdd, wall)[1];
    }
    joint_accelerations(path, t, acc);
    counting = false;
    EXPECT_EQ(allocations, 0) << name;
    EXPECT_TRUE(std::isfinite(sink + acc[10][0]));
  }
}

TEST(NoAlloc, IkAndSingularity) {
  // wrist_offset: the general solver's 1D search (spec/robots.md "Every 6R arm"); random6r
  // (tests/dh_chains.py): its polynomial method.
  for (const char* name : {"puma_like", "ur_like", "wrist_offset", "random6r"}) {
    const std::string dir = std::string(name) == "random6r" ? WELDCPP_TEST_DATA_DIR : WELDCPP_URDF_DIR;
    const Robot robot = Robot::from_urdf_file(dir + "/" + name + ".urdf");
    RobotData data(robot);
    const IkSolver solver(robot);
    IkSolutions solutions;
    Vector6d q = (Vector6d() << 0.2, -0.6, 0.9, 0.3, 1.1, -0.4).finished();
    int total = 0;
    double sink = 0;
    counting = true;
    allocations = 0;
    for (int k = 0; k < 100; ++k) {
      q[k % 6] += 0.01;
      solver.solve(fk(robot, data, q), solutions);
      total += solutions.count;
      sink += solver.singularity(q).min();
    }
    counting = false;
    EXPECT_EQ(allocations, 0) << name;
    EXPECT_GE(total, 100);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

// A closed tube as a triangle mesh (FCL BVH), axis along z: `around` x `along` quads.
std::shared_ptr<TriangleMesh> tube_mesh(double radius, double length, int around, int along) {
  auto m = std::make_shared<TriangleMesh>();
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      m->vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), length * (double(j) / along - 0.5));
    }
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const int v = j * around + i, r = j * around + (i + 1) % around;
      m->triangles.emplace_back(v, r, r + around);
      m->triangles.emplace_back(v, r + around, v + around);
    }
  return m;
}

TEST(NoAlloc, CompletePerSampleCheckNearADenseMesh) {
  // issue 11: the whole per-sample check (FK of every link, singularity, static torques,
  // the margin check) allocates nothing where the capsule bounds settle every pair: here a
  // 4,000-triangle tube 1-4 cm beside the arm (clear), and the same tube across the arm
  // with the verdict-only query (the free spin's search), where an inner bound proves the
  // collision. Pairs the bounds cannot settle go to FCL 0.7, which allocates per query (a
  // primitive pair: its libccd objects; a mesh pair: also one per triangle).
  const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/ur_like.urdf");
  const RobotCollisionModel model(robot);
  RobotData data(robot);
  CollisionData cdata(robot, model);
  const IkSolver solver(robot);
  const Pose base = Pose::Identity();
  // The arm upright, clear of itself (found by a random search).
  const Vector6d q = (Vector6d() << 0.0, 1.44, 0.27, 2.73, 1.98, -3.12).finished();
  std::vector<Pose> links(robot.links().size());
  link_poses(robot, data, q, base, links.data());
  int link3 = 0;
  while (robot.links()[size_t(link3)].name != "link3") ++link3;
  // The tube upright beside the elbow (link3's origin), moved out along +y until it is
  // clear by the margin but within 4 cm of the arm.
  const auto mesh = tube_mesh(0.05, 0.5, 100, 20);
  const Eigen::Vector3d elbow = links[size_t(link3)].translation();
  CheckRequest request;
  request.report = Report::First;
  CheckResult result;
  double offset = -1;
  for (double y = 0.0; y < 0.5 && offset < 0; y += 0.0025) {
    Scene probe;
    Pose p = Pose::Identity();
    p.translation() = elbow + Eigen::Vector3d(0, y, 0);
    probe.add("tube", CollisionShape::mesh(mesh), p, false);
    CheckRequest wide = request;
    wide.margin = 0.04;
    check(probe, robot, model, cdata, q, base, request, result);
    const bool clear = result.ok;
    check(probe, robot, model, cdata, q, base, wide, result);
    if (clear && !result.ok && y > 0.005) offset = y + 0.005;  // a little more than just clear
  }
  ASSERT_GT(offset, 0) << "no placement of the tube 1-4 cm from the arm";
  Scene near, across;
  Pose p_near = Pose::Identity(), p_across = Pose::Identity();
  p_near.translation() = elbow + Eigen::Vector3d(0, offset, 0);
  p_across.translation() = elbow;
  near.add("tube", CollisionShape::mesh(mesh), p_near, false);
  across.add("tube", CollisionShape::mesh(mesh), p_across, false);
  CheckRequest verdict = request;
  verdict.verdict_only = true;
  check(near, robot, model, cdata, q, base, request, result);  // first calls size the result
  ASSERT_TRUE(result.ok);
  check(across, robot, model, cdata, q, base, verdict, result);
  ASSERT_FALSE(result.ok);
  gravity_torques(robot, data, q, base);
  double sink = 0;
  int clear = 0, hit = 0;
  // Self pairs the bounds leave undecided go to FCL in this posture: the same pairs are
  // counted on an empty scene and taken off, so what is measured is the robot against the
  // mesh.
  Scene empty;
  check(empty, robot, model, cdata, q, base, request, result);
  long near_allocations = 0, self_allocations = 0, across_allocations = 0;
  for (int k = 0; k < 50; ++k) {
    allocations = 0;
    counting = true;
    sink += solver.singularity(q).min() + gravity_torques(robot, data, q, base)[1];
    check(near, robot, model, cdata, q, base, request, result);
    counting = false;
    near_allocations += allocations;
    clear += result.ok;
    allocations = 0;
    counting = true;
    check(empty, robot, model, cdata, q, base, request, result);
    counting = false;
    self_allocations += allocations;
    allocations = 0;
    counting = true;
    check(across, robot, model, cdata, q, base, verdict, result);
    counting = false;
    across_allocations += allocations;
    hit += !result.ok;
  }
  EXPECT_EQ(near_allocations, self_allocations);
  EXPECT_EQ(across_allocations, 0);
  EXPECT_EQ(clear, 50);
  EXPECT_EQ(hit, 50);
  EXPECT_TRUE(std::isfinite(sink));
}
