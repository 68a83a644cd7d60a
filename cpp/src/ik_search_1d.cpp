// The general IK's 1D search (ik_general.hpp, Method::kSearchWrist / kSearchJoint6),
// after IK-Geo's 1D searches (Elias and Wen 2022): one joint is sampled over a turn; at each
// sample a position subproblem gives joints 1-3 on up to four labelled branches, and the
// residual is the one orientation condition left (the angle between two axes). Each sign change of a branch's residual is a root, bracketed and
// refined in the searched angle, then completed by the two remaining joints and polished.
// Where a branch ends between two samples (a fold of the subproblem) or its residual
// nearly touches zero without changing sign (two close roots), the configuration there
// seeds the Newton polish instead.
#include <cmath>

#include "ik_general.hpp"

namespace weldcpp::ik_general {
namespace {

struct Branch {
  bool valid = false;
  double e = 0;
  Position3R s{};
};

// The pieces of one search, for one target.
struct Search {
  const Rows& r;
  const Position3RProblem& pb;
  Method method;
  Pose T06;
  Eigen::Vector3d z6, o5;  // joint 4 searched: axis 6 and the point where axes 5 and 6 meet
  Eigen::Vector3d c5;      // joint 6 searched: where axes 4 and 5 meet, in frame 5 (fixed)
  Eigen::Vector3d axis5_in_5;  // joint 6 searched: axis 5 (z of frame 4) in frame 5 (fixed)
  Eigen::Matrix3d undo_alpha5;

  Search(const Rows& rows, const Position3RProblem& problem, Method m, const Pose& t06)
      : r(rows), pb(problem), method(m), T06(t06) {
    z6 = T06.linear().col(2);
    o5 = T06.translation() - r[5].d * z6;
    c5 = row_transform(r[4], 0.0).inverse().translation();
    axis5_in_5 = Eigen::Vector3d(0, r[4].sa, r[4].ca);
    undo_alpha5 = Eigen::AngleAxisd(-std::atan2(r[4].sa, r[4].ca), Eigen::Vector3d::UnitX()).toRotationMatrix();
  }

  Eigen::Matrix3d rot(int row, double theta) const { return row_transform(r[size_t(row)], theta).linear(); }

  // The subproblem at searched angle x, branch by branch (labels 0..3).
  void branches(double x, Branch (&b)[4]) const {
    for (Branch& one : b) one.valid = false;
    Position3R sols[4];
    int n;
    if (method == Method::kSearchWrist) {
      // Where axes 5 and 6 meet, (0, 0, d5) in frame 4, seen from frame 3.
      const Eigen::Vector3d w = row_transform(r[3], x) * Eigen::Vector3d(0, 0, r[4].d);
      n = solve_position_3r(pb, w, o5, sols);
    } else {
      // Where axes 4 and 5 meet, (0, 0, d4) in frame 3: fixed in frame 5, so known in
      // frame 0 given theta_6.
      const Eigen::Vector3d o4 = T06 * (row_transform(r[5], x).inverse() * c5);
      n = solve_position_3r(pb, Eigen::Vector3d(0, 0, r[3].d), o4, sols);
    }
    for (int k = 0; k < n; ++k) {
      Branch& one = b[sols[k].branch & 3];
      one.valid = true;
      one.s = sols[k];
      one.e = residual(x, one.s);
    }
  }

  // Axis 5 in frame 3 (joint 6 searched).
  Eigen::Vector3d axis5_in_3(double x, const Eigen::Matrix3d& R03) const {
    return R03.transpose() * T06.linear() * rot(5, x).transpose() * axis5_in_5;
  }

  double residual(double x, const Position3R& s) const {
    const Eigen::Matrix3d R03 = rot(0, s.t[0]) * rot(1, s.t[1]) * rot(2, s.t[2]);
    if (method == Method::kSearchWrist) return (R03 * rot(3, x)).col(2).dot(z6) - r[4].ca;
    // Axis 5 makes the angle alpha_4 with axis 4 (z of frame 3).
    return axis5_in_3(x, R03).z() - r[3].ca;
  }

  // All six angles from the searched one and a branch, the other two by the orientation.
  Thetas complete(double x, const Position3R& s) const {
    const Eigen::Matrix3d R03 = rot(0, s.t[0]) * rot(1, s.t[1]) * rot(2, s.t[2]);
    if (method == Method::kSearchWrist) {
      Thetas t = {s.t[0], s.t[1], s.t[2], x, 0, 0};
      const Eigen::Matrix3d R04 = R03 * rot(3, x);
      // Axis 6 in frame 4 = Rz(theta_5) (0, -sa5, ca5).
      const Eigen::Vector3d v = R04.transpose() * z6;
      t[4] = std::atan2(v.x() * r[4].sa, -v.y() * r[4].sa);
      const Eigen::Matrix3d M = (R04 * rot(4, t[4])).transpose() * T06.linear();  // Rz(theta_6)
      t[5] = std::atan2(M(1, 0), M(0, 0));
      return t;
    }
    Thetas t = {s.t[0], s.t[1], s.t[2], 0, 0, x};
    // Axis 5 in frame 3 = Rz(theta_4) (0, -sa4, ca4).
    const Eigen::Vector3d v = axis5_in_3(x, R03);
    t[3] = std::atan2(v.x() * r[3].sa, -v.y() * r[3].sa);
    // Rz(theta_5) = R34^T R35 Rx(-alpha_5), R35 = R03^T R06 R56^T.
    const Eigen::Matrix3d N =
        rot(3, t[3]).transpose() * R03.transpose() * T06.linear() * rot(5, x).transpose() * undo_alpha5;
    t[4] = std::atan2(N(1, 0), N(0, 0));
    return t;
  }
};

}  // namespace

struct GeneralIk::Candidate {
  double x;
  Position3R s;
};

void GeneralIk::search_1d(const Pose& target, const Pose& T06, GeneralSolutions& out) const {
  const Search search(rows_, position_, method_, T06);
  constexpr int N = kSamples1d;
  Branch b[N][4];
  double x[N];
  for (int k = 0; k < N; ++k) {
    x[k] = -M_PI + 2 * M_PI * k / N;
    search.branches(x[k], b[k]);
  }
  // Polish from a sample's configuration (a fold or a near-touch).
  auto seed = [&](double at, const Position3R& s) { accept(target, search.complete(at, s), 30, out); };
  for (int k = 0; k < N; ++k) {
    const int k1 = (k + 1) % N;
    const double lo_x = x[k], hi_x = k1 ? x[k1] : M_PI;
    for (int label = 0; label < 4; ++label) {
      const Branch &lo = b[k][label], &hi = b[k1][label];
      if (lo.valid && hi.valid) {
        if ((lo.e < 0) != (hi.e < 0)) {
          // Illinois false position on the branch's residual.
          double a = lo_x, fa = lo.e, c = hi_x, fc = hi.e;
          Position3R best = std::abs(fa) < std::abs(fc) ? lo.s : hi.s;
          double best_x = std::abs(fa) < std::abs(fc) ? a : c;
          int side = 0;
          bool lost = false;
          for (int it = 0; it < 60 && c - a > 1e-14; ++it) {
            const double m = (a * fc - c * fa) / (fc - fa);
            const double mid = (m > a && m < c) ? m : 0.5 * (a + c);
            Branch here[4];
            search.branches(mid, here);
            if (!here[label].valid) {
              lost = true;
              break;
            }
            const double fm = here[label].e;
            best = here[label].s;
            best_x = mid;
            if (fm == 0) break;
            if ((fm < 0) == (fa < 0)) {
              a = mid, fa = fm;
              if (side == -1) fc *= 0.5;
              side = -1;
            } else {
              c = mid, fc = fm;
              if (side == 1) fa *= 0.5;
              side = 1;
            }
          }
          accept(target, search.complete(best_x, best), lost || best.clamped ? 30 : 8, out);
        } else if (std::abs(lo.e) < 0.1) {
          // A local minimum of |e| without a sign change: two roots may lie close by.
          const int km = (k + N - 1) % N;
          const Branch& before = b[km][label];
          if (before.valid && std::abs(lo.e) <= std::abs(before.e) && std::abs(lo.e) <= std::abs(hi.e) &&
              (before.e < 0) == (lo.e < 0))
            seed(lo_x, lo.s);
        }
      } else if (lo.valid != hi.valid) {
        // The branch ends between the samples (the subproblem folds): a root may lie
        // between the last sample and the fold.
        if (lo.valid) seed(lo_x, lo.s);
        if (hi.valid) seed(hi_x, hi.s);
      }
    }
  }
}

}  // namespace weldcpp::ik_general
