// The C++ IK API alone (no Python): FK(IK(X)) = X and IK(FK(q)) contains q, both robots.
#include <gtest/gtest.h>

#include <random>

#include "weldcpp/ik.hpp"
#include "weldcpp/kinematics.hpp"

using namespace weldcpp;

class Ik : public ::testing::TestWithParam<std::string> {
 protected:
  Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + GetParam() + ".urdf");
};

TEST_P(Ik, RoundTrip) {
  RobotData data(robot);
  const IkSolver solver(robot);
  IkSolutions out;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 1000; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    const Pose X = fk(robot, data, q);
    solver.solve(X, out);
    ASSERT_GE(out.count, 1);
    double best = 1e9;
    for (int s = 0; s < out.count; ++s) {
      const Pose Y = fk(robot, data, out[s].q);
      EXPECT_LT((Y.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9);
      Vector6d d = out[s].q - q;
      for (int i = 0; i < 6; ++i) d[i] = std::remainder(d[i], 2 * M_PI);
      best = std::min(best, d.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(best, 1e-8);
  }
}

TEST_P(Ik, UnreachableGivesNone) {
  const IkSolver solver(robot);
  IkSolutions out;
  Pose far = Pose::Identity();
  far.translation() << 3.0, 0.0, 0.2;
  solver.solve(far, out);
  EXPECT_EQ(out.count, 0);
}

INSTANTIATE_TEST_SUITE_P(BundledRobots, Ik, ::testing::Values("puma_like", "ur_like"));
