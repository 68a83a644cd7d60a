// Pieces of the general IK's 1D search that its speed work (issue 25) added: the position
// subproblem solving one branch label alone, and the polish stopping on a known solution.
#include <gtest/gtest.h>

#include <random>

#include "weldcpp/model/dh.hpp"
#include "weldcpp/model/robot.hpp"
#include "../src/ik/ik_general.hpp"

using namespace weldcpp;
using namespace weldcpp::ik_general;

namespace {

Rows rows_of_urdf(const char* name) {
  return rows_of(extract_dh(Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name)));
}

// A1(t1) A2(t2) A3(t3) w from a solution's cos and sin, by the DH rows (not the subproblem).
Eigen::Vector3d place(const Rows& r, const Position3R& s, const Eigen::Vector3d& w) {
  Pose T = Pose::Identity();
  for (int i = 0; i < 3; ++i) T = T * row_transform(r[size_t(i)], std::atan2(s.s[i], s.c[i]));
  return T * w;
}

}  // namespace

// With `only`, the subproblem returns exactly the solution the full solve labels so (the
// same numbers, bit for bit: the 1D search's roots must not move), or none when the full
// solve has no solution of that label; each exact solution places w at P.
TEST(IkGeneralParts, OneBranchOfThePositionSubproblemIsThatOfTheFullSolve) {
  for (const char* arm : {"crx10ia_l.urdf", "wrist_offset.urdf"}) {
    const Rows r = rows_of_urdf(arm);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-M_PI, M_PI), len(-0.6, 0.6);
    int compared = 0, exact = 0;
    for (int k = 0; k < 500; ++k) {
      Position3RProblem pb;
      pb.r1 = r[0], pb.r2 = r[1], pb.r3 = r[2];
      pb.least_squares = k % 2 == 0;
      ASSERT_TRUE(pb.linear()) << arm;
      const Eigen::Vector3d w(len(rng), len(rng), len(rng));
      // Half the targets reachable (placed by random angles), half arbitrary points.
      Position3R gen{};
      for (int i = 0; i < 3; ++i) gen.c[i] = std::cos(u(rng)), gen.s[i] = std::sin(u(rng));
      for (int i = 0; i < 3; ++i) {
        const double n = std::hypot(gen.c[i], gen.s[i]);
        gen.c[i] /= n, gen.s[i] /= n;
      }
      const Eigen::Vector3d P = k % 4 < 2 ? place(r, gen, w) : Eigen::Vector3d(len(rng), len(rng), len(rng));
      Position3R all[4], one[4];
      const int n = solve_position_3r(pb, w, P, all);
      for (int label = 0; label < 4; ++label) {
        const int m = solve_position_3r(pb, w, P, one, label);
        int in_all = -1;
        for (int i = 0; i < n; ++i)
          if ((all[i].branch & 3) == label) in_all = i;
        ASSERT_EQ(m, in_all >= 0 ? 1 : 0) << arm << " pose " << k << " label " << label;
        if (!m) continue;
        ++compared;
        const Position3R &a = all[in_all], &b = one[0];
        for (int i = 0; i < 3; ++i) {
          EXPECT_EQ(a.c[i], b.c[i]);
          EXPECT_EQ(a.s[i], b.s[i]);
        }
        EXPECT_EQ(a.branch, b.branch);
        EXPECT_EQ(a.fold, b.fold);
        EXPECT_EQ(a.clamped, b.clamped);
        EXPECT_EQ(a.excess, b.excess);
        if (!b.clamped && !b.fold) {
          ++exact;
          EXPECT_LT((place(r, b, w) - P).norm(), 1e-9) << arm << " pose " << k;
        }
      }
    }
    EXPECT_GT(compared, 500) << arm;
    EXPECT_GT(exact, 300) << arm;
  }
}

// A polish given the known solutions stops, not converged and flagged, once a step lands
// within the duplicate distance of one; without them the same start converges to that root
// (so nothing new was given up), and a start near no known root converges as before.
TEST(IkGeneralParts, PolishStopsOnAKnownSolution) {
  const Rows r = rows_of_urdf("crx10ia_l.urdf");
  const Pose tool = Pose::Identity();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), dir(-1, 1);
  int stopped = 0;
  for (int k = 0; k < 50; ++k) {
    Thetas root;
    for (double& x : root) x = u(rng);
    const Pose target = chain_pose(r, tool, root);
    Thetas seed = root;
    for (double& x : seed) x += 0.02 * dir(rng);
    Thetas free_run = seed, with_known = seed;
    const PolishResult a = polish(r, tool, target, free_run, 30, 1e-9);
    const PolishResult b = polish(r, tool, target, with_known, 30, 1e-9, &root, 1, 1e-6);
    if (!a.converged) continue;
    double d = 0;
    for (int i = 0; i < kDof; ++i) d = std::max(d, std::abs(std::remainder(free_run[size_t(i)] - root[size_t(i)], 2 * M_PI)));
    if (d > 1e-6) continue;  // the seed fell into another root's basin: not this test's case
    ++stopped;
    EXPECT_TRUE(b.duplicate) << k;
    EXPECT_FALSE(b.converged) << k;
    EXPECT_LE(b.iterations, a.iterations) << k;
    // A known solution elsewhere (the root moved by 1 rad in joint 1) does not stop it.
    Thetas other = root;
    other[0] += 1.0;
    Thetas again = seed;
    const PolishResult c = polish(r, tool, target, again, 30, 1e-9, &other, 1, 1e-6);
    EXPECT_FALSE(c.duplicate) << k;
    EXPECT_TRUE(c.converged) << k;
    EXPECT_EQ(again, free_run) << k;
  }
  EXPECT_GT(stopped, 40);
}
