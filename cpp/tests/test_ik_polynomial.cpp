// The general IK's polynomial method (cpp/src/ik/ik_polynomial.cpp) on a random 6R arm with
// no special axis pattern (data/random6r.urdf, written by tests/dh_chains.py). The oracle is
// KDL's forward kinematics (fk), which the method never calls: each random joint vector's
// pose must give that joint vector back among the solutions, and every solution must reach
// the pose. Completeness against the brute force is tests/test_ik_general.py.
#include <gtest/gtest.h>

#include <random>

#include "weldcpp/ik/ik.hpp"
#include "weldcpp/model/kinematics.hpp"

using namespace weldcpp;

namespace {

double wrapped_distance(const Vector6d& a, const Vector6d& b) {
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * M_PI)));
  return d;
}

}  // namespace

TEST(IkPolynomial, ARandomArmGetsThePolynomialAndItsSolutionsAreExact) {
  const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_TEST_DATA_DIR) + "/random6r.urdf");
  RobotData data(robot);
  const IkSolver solver(robot);
  ASSERT_EQ(solver.family(), IkFamily::General);
  EXPECT_EQ(solver.method(), "polynomial_raghavan_roth") << solver.method_reason();

  std::mt19937 rng(25);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  IkSolutions solutions;
  int near_singular = 0, total = 0;
  const int n = 300;
  for (int k = 0; k < n; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    const Pose X = fk(robot, data, q);
    solver.solve(X, solutions);
    total += solutions.count;
    bool has = false;
    for (int s = 0; s < solutions.count; ++s) {
      const Pose Y = fk(robot, data, solutions[s].q);
      EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9) << k;
      EXPECT_LT(Eigen::AngleAxisd(Y.linear().transpose() * X.linear()).angle(), 1e-9) << k;
      has = has || wrapped_distance(solutions[s].q, q) < 1e-6;
    }
    // Near a singularity (Jacobian equivalent within 1 degree) two roots may merge.
    if (!has && solver.singularity(q).jacobian_deg < 1.0) ++near_singular;
    else EXPECT_TRUE(has) << "pose " << k << ": the generating joints are not among " << solutions.count;
  }
  // A random 6R has 2 to 16 real solutions, and on average a few (Raghavan and Roth); the
  // per-pose check above is the oracle, this guards against a solver returning only the
  // generating joints.
  EXPECT_GT(total, 2 * n);
  EXPECT_LE(near_singular, 3);
}
