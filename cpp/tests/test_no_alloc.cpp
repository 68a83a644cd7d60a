// design.md: the hot path does not allocate. malloc/calloc/realloc are interposed (glibc)
// and operator new goes through malloc, so every heap allocation of KDL, Eigen or ours
// inside the measured region is counted.
#include <gtest/gtest.h>

#include <cstdlib>

#include "weldcpp/dynamics.hpp"
#include "weldcpp/ik.hpp"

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
  for (const char* name : {"puma_like", "ur_like"}) {
    const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf");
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
