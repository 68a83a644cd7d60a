// The C++ IK API alone (no Python): FK(IK(X)) = X and IK(FK(q)) contains q, both robots.
#include <gtest/gtest.h>

#include <random>

#include "weldcpp/ik/ik.hpp"
#include "weldcpp/model/kinematics.hpp"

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

// spec/robots.md "Every 6R arm": the general solver also solves the closed-form arms, and
// gives the same set of solutions (within 1e-6 rad), in canonical order.
bool same_angles(const Vector6d& a, const Vector6d& b, double tol) {
  for (int i = 0; i < 6; ++i)
    if (std::abs(std::remainder(a[i] - b[i], 2 * M_PI)) > tol) return false;
  return true;
}

TEST_P(Ik, GeneralSolverEqualsTheClosedForm) {
  RobotData data(robot);
  const IkSolver solver(robot);
  IkSolutions closed, general;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  int compared = 0;
  for (int k = 0; k < 1000; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    // Near a singularity the two may split a double root differently: compared elsewhere.
    if (solver.singularity(q).min() < 1.0) continue;
    const Pose X = fk(robot, data, q);
    solver.solve(X, closed);
    solver.solve_general(X, general);
    ++compared;
    ASSERT_EQ(general.count, closed.count) << "pose " << k << " q " << q.transpose();
    for (int s = 0; s < closed.count; ++s) {
      int matches = 0;
      for (int g = 0; g < general.count; ++g) matches += same_angles(closed[s].q, general[g].q, 1e-6);
      EXPECT_EQ(matches, 1) << "pose " << k << " solution " << s;
    }
    for (int g = 0; g + 1 < general.count; ++g) {
      EXPECT_EQ(general[g].label, g);
      EXPECT_TRUE(std::lexicographical_compare(general[g].q.data(), general[g].q.data() + 6, general[g + 1].q.data(),
                                               general[g + 1].q.data() + 6));
    }
  }
  EXPECT_GT(compared, 900);
}

// The paper's third morphology (urdf/wrist_offset.urdf): no closed form, the 1D search over
// joint 4. FK(IK(X)) = X within 1e-9 for every solution, and the generating q is among them
// at every pose not within a degree of a singularity (near one, two solutions may merge
// into the continuum the search brackets as one; tests/test_ik_general.py counts those).
TEST(IkGeneral, WristOffsetRoundTrip) {
  const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/wrist_offset.urdf");
  RobotData data(robot);
  const IkSolver solver(robot);
  ASSERT_EQ(solver.family(), IkFamily::General);
  EXPECT_EQ(solver.method(), "search_1d_joint4");
  IkSolutions out;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  int checked = 0, counts[17] = {};
  for (int k = 0; k < 1000; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    const Pose X = fk(robot, data, q);
    solver.solve(X, out);
    ++counts[out.count];
    for (int s = 0; s < out.count; ++s)
      EXPECT_LT((fk(robot, data, out[s].q).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    if (solver.singularity(q).min() < 1.0) continue;
    ++checked;
    bool found = false;
    for (int s = 0; s < out.count; ++s) found |= same_angles(out[s].q, q, 1e-8);
    EXPECT_TRUE(found) << "pose " << k << " q " << q.transpose();
  }
  EXPECT_GT(checked, 850);
  EXPECT_GT(counts[12] + counts[14] + counts[16], 0);  // more than the closed forms' 8
}
