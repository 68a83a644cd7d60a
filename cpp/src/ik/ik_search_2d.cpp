// The general IK's 2D search (ik_general.hpp, Method::kSearch2d), for arms with no pair of
// end axes meeting (IK-Geo's general 6R case is a 2D search too): joints 5 and 6 are
// sampled on a grid. At each grid point frame 4 is known from the pose, so the foot of the
// common normal of axes 4 and 5, (0, 0, d4) in frame 3 and (-a4, 0, 0) in frame 4, is a
// position subproblem of joints 1-3 (Pieper's quartic, up to four solutions), and what is
// left is the direction of axis 4: two residuals. Every grid point whose residual is a local
// minimum over its neighbours on the grid, and small, seeds the Newton polish.
#include <cmath>

#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {
namespace {

// Grid points with a residual below this seed the polish even when not a local minimum.
constexpr double kSmallResidual = 0.15;
// A seed within this (rad, every joint) of a solution found already is skipped.
constexpr double kNearFound = 0.02;

bool near_a_solution(const Thetas& t, const GeneralSolutions& out) {
  for (int k = 0; k < out.count; ++k)
    if (within_wrapped(out.t[size_t(k)], t, kNearFound)) return true;
  return false;
}

struct GridPoint {
  int n = 0;
  Position3R s[4];
  double e[4];   // |z3 - z3*|: axis 4's direction, from joints 1-3 against the pose's
  double t4[4];  // joint 4 from the rest of the orientation
};

}  // namespace

void GeneralIk::search_2d(const Pose& target, const Pose& T06, GeneralSolutions& out) const {
  constexpr int G = kGrid2d;
  const Rows& r = rows_;
  auto grid_angle = [](int i) { return -M_PI + 2 * M_PI * i / G; };
  // One grid per thread, kept between calls (48 x 48 points: too large for the stack, and
  // no allocation per call).
  static thread_local GridPoint grid[G][G];
  const Eigen::Matrix3d undo_alpha4 =
      Eigen::AngleAxisd(-std::atan2(r[3].sa, r[3].ca), Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (int i = 0; i < G; ++i) {
    for (int j = 0; j < G; ++j) {
      GridPoint& g = grid[i][j];
      const Pose T04 = T06 * (row_transform(r[4], grid_angle(i)) * row_transform(r[5], grid_angle(j))).inverse();
      const Eigen::Vector3d foot = T04 * Eigen::Vector3d(-r[3].a, 0, 0);
      const Eigen::Vector3d z3_target = T04.linear() * Eigen::Vector3d(0, r[3].sa, r[3].ca);
      g.n = solve_position_3r(position_, Eigen::Vector3d(0, 0, r[3].d), foot, g.s);
      for (int k = 0; k < g.n; ++k) {
        const Eigen::Matrix3d R03 = row_transform(r[0], g.s[k].angle(0)).linear() *
                                    row_transform(r[1], g.s[k].angle(1)).linear() *
                                    row_transform(r[2], g.s[k].angle(2)).linear();
        g.e[k] = (R03.col(2) - z3_target).norm();
        const Eigen::Matrix3d N = R03.transpose() * T04.linear() * undo_alpha4;  // ~ Rz(theta_4)
        g.t4[k] = std::atan2(N(1, 0) - N(0, 1), N(0, 0) + N(1, 1));
      }
    }
  }
  // A candidate is a local minimum of the residual among the nearest solutions of the
  // eight neighbouring grid points (nearest in joints 1-3: branches are not labelled here).
  auto near_residual = [&](const GridPoint& g, const Position3R& s) {
    double best_d = 1e300, e = 1e300;
    for (int k = 0; k < g.n; ++k) {
      double d = 0;
      for (int m = 0; m < 3; ++m) d = std::max(d, std::abs(std::remainder(g.s[k].angle(m) - s.angle(m), 2 * M_PI)));
      if (d < best_d) best_d = d, e = g.e[k];
    }
    return best_d < 0.5 ? e : 1e300;
  };
  for (int i = 0; i < G; ++i) {
    for (int j = 0; j < G; ++j) {
      const GridPoint& g = grid[i][j];
      for (int k = 0; k < g.n; ++k) {
        if (g.e[k] > 0.5) continue;
        // Seeds: the local minima, and every point whose residual is small (two roots in
        // one cell share a minimum).
        bool minimum = true;
        for (int di = -1; di <= 1 && minimum; ++di)
          for (int dj = -1; dj <= 1 && minimum; ++dj)
            if (di || dj) minimum = near_residual(grid[(i + di + G) % G][(j + dj + G) % G], g.s[k]) >= g.e[k];
        if (!minimum && g.e[k] >= kSmallResidual) continue;
        const Thetas t = {g.s[k].angle(0), g.s[k].angle(1), g.s[k].angle(2), g.t4[k], grid_angle(i), grid_angle(j)};
        // A seed next to a solution found already would only find it again.
        if (near_a_solution(t, out)) continue;
        accept(target, t, 40, out);
      }
    }
  }
}

}  // namespace weldcpp::ik_general
