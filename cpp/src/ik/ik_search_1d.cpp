// The general IK's 1D search (ik_general.hpp, Method::kSearchWrist / kSearchJoint6),
// after IK-Geo's 1D searches (Elias and Wen 2022): one joint is sampled over a turn; at each
// sample a position subproblem gives joints 1-3 on up to four labelled branches, and the
// residual is the one orientation condition left (the angle between two axes). Each sign change of a branch's residual is a root, bracketed and
// refined in the searched angle, then completed by the two remaining joints and polished.
// Where a branch ends between two samples (a fold of the subproblem) or its residual
// nearly touches zero without changing sign (two close roots), the configuration there
// seeds the Newton polish instead.
#include <cmath>

#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {
namespace {

// Clamped roots farther out of reach than this (Position3R::excess) seed nothing.
constexpr double kClampedSeed = 0.1;

// No default member initialisers: search_1d keeps 64 x 4 of them a call, and branches()
// sets `valid` on each before use (zeroing 20 kB a call showed in the profile, issue 25).
struct Branch {
  bool valid;
  double e;
  Position3R s;
};

// Where a branch's residual crosses zero between two samples lo and hi, by inverse
// interpolation (x as a polynomial in e) through them and their neighbours before and
// after where those are on the branch, unclamped and keep e monotone: within about h^4 of
// the root for samples h apart, against h^2 for the chord (about 3 evaluations of the
// refinement fewer). NAN where no neighbour qualifies.
double inverse_interpolation(const Branch& before, const Branch& lo, const Branch& hi, const Branch& after,
                             double lo_x, double hi_x) {
  if (lo.s.clamped || hi.s.clamped) return NAN;
  const double h = hi_x - lo_x;
  double x[4], y[4];
  int n = 0;
  const bool rising = hi.e > lo.e;
  if (before.valid && !before.s.clamped && (rising ? before.e < lo.e : before.e > lo.e))
    x[n] = lo_x - h, y[n++] = before.e;
  x[n] = lo_x, y[n++] = lo.e;
  x[n] = hi_x, y[n++] = hi.e;
  if (after.valid && !after.s.clamped && (rising ? after.e > hi.e : after.e < hi.e))
    x[n] = hi_x + h, y[n++] = after.e;
  if (n == 2) return NAN;
  double g = 0;
  for (int i = 0; i < n; ++i) {
    double w = x[i];
    for (int j = 0; j < n; ++j)
      if (j != i) w *= y[j] / (y[j] - y[i]);
    g += w;
  }
  return g;
}

// R^T v for a row's rotation R = Rz(t) Rx(alpha), t given by cos and sin.
inline Eigen::Vector3d rotate_back(const Row& r, double c, double s, const Eigen::Vector3d& v) {
  const double x = c * v.x() + s * v.y(), y = -s * v.x() + c * v.y();
  return {x, r.ca * y + r.sa * v.z(), -r.sa * y + r.ca * v.z()};
}

// The pieces of one search, for one target.
struct Search {
  const Rows& r;
  const Position3RProblem& pb;
  Method method;
  Pose T06;
  Eigen::Vector3d z6, o5;       // joint 4 searched: axis 6 and the point where axes 5 and 6 meet
  Eigen::Vector3d w4;           // joint 4 searched: where axes 5 and 6 meet, in frame 3, at theta_4 = 0
  Eigen::Vector3d c5;           // joint 6 searched: where axes 4 and 5 meet, in frame 5 (fixed)
  Eigen::Vector3d axis5_in_5;   // joint 6 searched: axis 5 (z of frame 4) in frame 5 (fixed)
  Eigen::Matrix3d undo_alpha5;

  Search(const Rows& rows, const Position3RProblem& problem, Method m, const Pose& t06)
      : r(rows), pb(problem), method(m), T06(t06) {
    z6 = T06.linear().col(2);
    o5 = T06.translation() - r[5].d * z6;
    // A4(theta) (0, 0, d5) = Rz(theta) ((a4, 0, d4) + Rx(alpha4) (0, 0, d5)).
    w4 = Eigen::Vector3d(r[3].a, -r[3].sa * r[4].d, r[3].d + r[3].ca * r[4].d);
    c5 = row_transform(r[4], 0.0).inverse().translation();
    axis5_in_5 = Eigen::Vector3d(0, r[4].sa, r[4].ca);
    undo_alpha5 = Eigen::AngleAxisd(-std::atan2(r[4].sa, r[4].ca), Eigen::Vector3d::UnitX()).toRotationMatrix();
  }

  Eigen::Matrix3d rot(int row, double theta) const { return row_transform(r[size_t(row)], theta).linear(); }

  // What the residual needs at one searched angle, shared by its branches.
  struct At {
    double c, s;
    Eigen::Vector3d w;  // joint 6 searched: axis 5 in frame 0 (R06 R56^T axis5_in_5)
  };

  // The subproblem at searched angle x (cos c, sin s), branch by branch (labels 0..3); only
  // branch `only` when it is 0..3.
  void branches(double c, double s, Branch (&b)[4], int only = -1) const {
    for (Branch& one : b) one.valid = false;
    Position3R sols[4];
    int n;
    At at{c, s, Eigen::Vector3d::Zero()};
    if (method == Method::kSearchWrist) {
      // Where axes 5 and 6 meet, seen from frame 3.
      const Eigen::Vector3d w(c * w4.x() - s * w4.y(), s * w4.x() + c * w4.y(), w4.z());
      n = solve_position_3r(pb, w, o5, sols, only);
    } else {
      // Where axes 4 and 5 meet, (0, 0, d4) in frame 3: fixed in frame 5, so known in
      // frame 0 given theta_6 (A6^-1 = Tz(-d6) Rz(-theta_6): a6 = alpha6 = 0, dh.hpp).
      const Eigen::Vector3d in6(c * c5.x() + s * c5.y(), -s * c5.x() + c * c5.y(), c5.z() - r[5].d);
      const Eigen::Vector3d a(c * axis5_in_5.x() + s * axis5_in_5.y(), -s * axis5_in_5.x() + c * axis5_in_5.y(),
                              axis5_in_5.z());
      at.w = T06.linear() * a;
      n = solve_position_3r(pb, Eigen::Vector3d(0, 0, r[3].d), T06 * in6, sols, only);
    }
    for (int k = 0; k < n; ++k) {
      const int label = sols[k].branch & 3;
      if (only >= 0 && label != only) continue;
      Branch& one = b[label];
      one.valid = true;
      one.s = sols[k];
      one.e = residual(at, one.s);
    }
  }

  // R03^T v from the branch's cos and sin.
  Eigen::Vector3d back_to_3(const Position3R& s, const Eigen::Vector3d& v) const {
    return rotate_back(r[2], s.c[2], s.s[2], rotate_back(r[1], s.c[1], s.s[1], rotate_back(r[0], s.c[0], s.s[0], v)));
  }

  double residual(const At& at, const Position3R& s) const {
    if (method == Method::kSearchWrist) {
      // Axis 5 (z of frame 4, R03 (sa4 sin, -sa4 cos, ca4)) makes the angle alpha_5 with axis 6.
      const Eigen::Vector3d v = back_to_3(s, z6);
      return r[3].sa * (at.s * v.x() - at.c * v.y()) + r[3].ca * v.z() - r[4].ca;
    }
    // Axis 5 makes the angle alpha_4 with axis 4 (z of frame 3).
    return back_to_3(s, at.w).z() - r[3].ca;
  }

  // A row's rotation Rz(t) Rx(alpha), t given by cos and sin.
  Eigen::Matrix3d rot_cs(int row, double c, double s) const {
    const Row& w = r[size_t(row)];
    Eigen::Matrix3d R;
    R << c, -s * w.ca, s * w.sa, s, c * w.ca, -c * w.sa, 0, w.sa, w.ca;
    return R;
  }

  // All six angles from the searched one and a branch, the other two by the orientation.
  Thetas complete(double x, const Position3R& s) const {
    const Eigen::Matrix3d R03 = rot_cs(0, s.c[0], s.s[0]) * rot_cs(1, s.c[1], s.s[1]) * rot_cs(2, s.c[2], s.s[2]);
    Thetas t = {s.angle(0), s.angle(1), s.angle(2), 0, 0, 0};
    const double cx = std::cos(x), sx = std::sin(x);
    if (method == Method::kSearchWrist) {
      t[3] = x;
      const Eigen::Matrix3d R04 = R03 * rot_cs(3, cx, sx);
      // Axis 6 in frame 4 = Rz(theta_5) (0, -sa5, ca5).
      const Eigen::Vector3d v = R04.transpose() * z6;
      const double c5 = -v.y() * r[4].sa, s5 = v.x() * r[4].sa, n5 = std::sqrt(c5 * c5 + s5 * s5);
      t[4] = std::atan2(s5, c5);
      const Eigen::Matrix3d M = (R04 * (n5 > 0 ? rot_cs(4, c5 / n5, s5 / n5) : rot(4, t[4]))).transpose() *
                                T06.linear();  // Rz(theta_6)
      t[5] = std::atan2(M(1, 0), M(0, 0));
      return t;
    }
    t[5] = x;
    const Eigen::Matrix3d R36t = T06.linear() * rot_cs(5, cx, sx).transpose();  // R03 R35
    // Axis 5 in frame 3 = Rz(theta_4) (0, -sa4, ca4).
    const Eigen::Vector3d v = R03.transpose() * R36t * axis5_in_5;
    const double c4 = -v.y() * r[3].sa, s4 = v.x() * r[3].sa, n4 = std::sqrt(c4 * c4 + s4 * s4);
    t[3] = std::atan2(s4, c4);
    // Rz(theta_5) = R34^T R35 Rx(-alpha_5), R35 = R03^T R06 R56^T.
    const Eigen::Matrix3d N =
        (n4 > 0 ? rot_cs(3, c4 / n4, s4 / n4) : rot(3, t[3])).transpose() * R03.transpose() * R36t * undo_alpha5;
    t[4] = std::atan2(N(1, 0), N(0, 0));
    return t;
  }
};

}  // namespace

void GeneralIk::search_1d(const Pose& target, const Pose& T06, GeneralSolutions& out) const {
  const Search search(rows_, position_, method_, T06);
  constexpr int N = kSamples1d;
  Branch b[N][4];
  for (int k = 0; k < N; ++k) search.branches(sample_c_[size_t(k)], sample_s_[size_t(k)], b[k]);
  // Polish from a sample's configuration (a fold or a near-touch).
  auto seed = [&](double at, const Position3R& s) { accept(target, search.complete(at, s), 30, out); };
  // The roots of one branch's residual between two samples (both valid).
  auto roots_between = [&](auto&& self, int label, double lo_x, const Branch& lo, double hi_x, const Branch& hi,
                           int depth, double guess) -> void {
    if (lo.s.clamped != hi.s.clamped && depth == 0) {
      // The subproblem's reach ends between them: the residual has a kink there, and the
      // interval can hold a root on either side of it (a root of the least-squares
      // extension beside the real one). The edge is bisected to 1/32 of the interval and
      // each side searched on its own.
      double p_x = lo_x, q_x = hi_x;
      Branch p = lo, q = hi;
      for (int it = 0; it < 5; ++it) {
        const double mid = 0.5 * (p_x + q_x);
        Branch here[4];
        search.branches(std::cos(mid), std::sin(mid), here, label);
        if (!here[label].valid) return;
        if (here[label].s.clamped == lo.s.clamped)
          p = here[label], p_x = mid;
        else
          q = here[label], q_x = mid;
      }
      self(self, label, lo_x, lo, p_x, p, 1, NAN);
      self(self, label, p_x, p, q_x, q, 1, NAN);
      self(self, label, q_x, q, hi_x, hi, 1, NAN);
      return;
    }
    if ((lo.e < 0) == (hi.e < 0)) return;
    // Secant steps on the branch's residual, kept inside the sign-change bracket (false
    // position, then bisection, where a step would leave it), to 1e-13 rad: cheaper steps
    // than the polish's, which then mostly has nothing left to do. The first iterate is the
    // inverse interpolation through the neighbouring samples when given (`guess`).
    double a = lo_x, fa = lo.e, c = hi_x, fc = hi.e;
    const bool lo_nearer = std::abs(fa) < std::abs(fc);
    Position3R best = lo_nearer ? lo.s : hi.s;
    double best_x = lo_nearer ? a : c;
    double p_x = best_x, p_f = lo_nearer ? fa : fc;  // the previous iterate (a bracket end at first)
    double q_x = NAN, q_f = 0;                      // the last iterate
    bool lost = false;
    for (int it = 0; it < 40 && c - a > 1e-13; ++it) {
      double mid;
      if (it == 0 && guess > a && guess < c)
        mid = guess;
      else if (it > 0 && q_f != p_f)
        mid = q_x - q_f * (q_x - p_x) / (q_f - p_f);
      else
        mid = (a * fc - c * fa) / (fc - fa);
      if (!(mid > a && mid < c)) mid = (a * fc - c * fa) / (fc - fa);
      if (!(mid > a && mid < c)) mid = 0.5 * (a + c);
      // The secant step about the error left: the last iterate is the root to 1e-13 rad.
      if (it > 0 && std::abs(mid - q_x) < 1e-13) break;
      Branch here[4];
      search.branches(std::cos(mid), std::sin(mid), here, label);
      if (!here[label].valid) {
        lost = true;
        break;
      }
      const double fm = here[label].e;
      best = here[label].s;
      best_x = mid;
      if (std::abs(fm) < 1e-15) break;
      if (it > 0) p_x = q_x, p_f = q_f;
      q_x = mid, q_f = fm;
      if ((fm < 0) == (fa < 0))
        a = mid, fa = fm;
      else
        c = mid, fc = fm;
    }
    // A root where the subproblem is clamped is a root of its least-squares extension: a
    // seed only when the point is nearly in reach there (a window narrower than the
    // samples), else nothing.
    if (best.excess < kClampedSeed) accept(target, search.complete(best_x, best), lost || best.clamped ? 30 : 10, out);
  };
  for (int k = 0; k < N; ++k) {
    const int k1 = (k + 1) % N;
    const double lo_x = sample_x_[size_t(k)], hi_x = k1 ? sample_x_[size_t(k1)] : M_PI;
    for (int label = 0; label < 4; ++label) {
      const Branch &lo = b[k][label], &hi = b[k1][label];
      if (lo.valid && hi.valid) {
        if ((lo.e < 0) != (hi.e < 0) || lo.s.clamped != hi.s.clamped)
          roots_between(roots_between, label, lo_x, lo, hi_x, hi, 0,
                        inverse_interpolation(b[(k + N - 1) % N][label], lo, hi, b[(k + 2) % N][label], lo_x, hi_x));
        // A local minimum of |e| without a sign change on either side: two roots may lie
        // close by (or touch, at a singular pose).
        const Branch& before = b[(k + N - 1) % N][label];
        if (std::abs(lo.e) < 0.1 && before.valid && std::abs(lo.e) <= std::abs(before.e) &&
            std::abs(lo.e) <= std::abs(hi.e) && (before.e < 0) == (lo.e < 0) && (hi.e < 0) == (lo.e < 0) &&
            !lo.s.clamped)
          seed(lo_x, lo.s);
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
