// Feasibility engine, free torch spin (spec/welding.md: without the camera constraint the
// spin about the wire is a redundancy the evaluation may choose). Dynamic programming over
// (sample, spin, IK solution): candidate spins every spin_step_deg, the spin changing by at
// most one step between samples, the IK solution followed by continuity; transitions must
// keep every rule, speed included (forward differences); the cost is the joint motion.
//
// Spins are counted against a frame that does not turn with the path: the nominal
// ("front") frames turn about the wire as the travel direction turns (on an arc), so
// candidate k at sample i is the nominal pose turned by k * step - drift_i, drift_i the
// nominal frames' accumulated turn about the wire. A constant k then keeps the torch's
// heading, whatever the seam does.
#include <cmath>
#include <limits>

#include "evaluation_sample.hpp"

namespace weldcpp {

using namespace evaluation_detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Dp {
  int n, spins;
  std::vector<IkSolutions> solutions;  // [sample * spins + spin]
  std::vector<std::uint8_t> state;     // memo: 0 unknown, 1 feasible, 2 not
  std::vector<double> cost;            // [(sample * spins + spin) * 8 + solution]
  std::vector<int> back;               // predecessor (spin * 8 + solution), -1 at the start
  std::vector<Vector6d> q;             // unwrapped joint angles of each reached state

  size_t id(int i, int k, int j) const { return (size_t(i) * spins + k) * 8 + j; }
};

}  // namespace

std::vector<PostureTrack> evaluate_path_free_spin(const EvaluationContext& ctx, const std::vector<Pose>& poses,
                                                  const std::vector<double>& times, const Pose& base,
                                                  const EvaluationRequest& request) {
  check_path(poses, times);
  if (!(request.spin_step_deg > 0 && request.spin_step_deg <= 180))
    throw std::invalid_argument("spin_step_deg: expected a step in (0, 180] degrees");
  const std::vector<Pose> local = in_base_frame(poses, base);
  Dp dp;
  dp.n = int(poses.size());
  dp.spins = int(std::ceil(360.0 / request.spin_step_deg - 1e-9));
  const double step = 2 * M_PI / dp.spins;
  std::vector<double> drift(size_t(dp.n), 0.0);
  for (int i = 1; i < dp.n; ++i) {
    const Eigen::Matrix3d M = poses[size_t(i) - 1].linear().transpose() * poses[size_t(i)].linear();
    drift[size_t(i)] = drift[size_t(i) - 1] + std::atan2(M(1, 0), M(0, 0));
  }
  auto spin_of = [&](int i, int k) { return k * step - drift[size_t(i)]; };
  dp.solutions.resize(size_t(dp.n) * dp.spins);
  for (int i = 0; i < dp.n; ++i)
    for (int k = 0; k < dp.spins; ++k)
      ctx.ik.solve(local[size_t(i)] * Eigen::AngleAxisd(spin_of(i, k), Eigen::Vector3d::UnitZ()),
                   dp.solutions[size_t(i) * dp.spins + k]);
  const size_t states = size_t(dp.n) * dp.spins * 8;
  dp.state.assign(states, 0);
  dp.cost.resize(states);
  dp.back.resize(states);
  dp.q.resize(states);

  SampleChecker checker(ctx, base, request);
  auto feasible = [&](int i, int k, int j) {
    std::uint8_t& s = dp.state[dp.id(i, k, j)];
    if (s == 0) {
      SampleVerdict v;
      Vector6d tau;
      checker.check(dp.solutions[size_t(i) * dp.spins + k][j].q, v, tau);
      s = v.feasible() ? 1 : 2;
    }
    return s == 1;
  };
  const Vector6d& vmax = ctx.robot.speed_limits();

  std::vector<PostureTrack> tracks;
  for (PostureLabel label = 0; label < 8; ++label) {
    bool present = false;
    std::fill(dp.cost.begin(), dp.cost.end(), kInf);
    std::fill(dp.back.begin(), dp.back.end(), -1);
    for (int k = 0; k < dp.spins; ++k) {
      const IkSolutions& s = dp.solutions[size_t(k)];
      for (int j = 0; j < s.count; ++j) {
        if (s[j].label != label) continue;
        present = true;
        if (!feasible(0, k, j)) continue;
        dp.cost[dp.id(0, k, j)] = 0;
        dp.q[dp.id(0, k, j)] = s[j].q;
      }
    }
    if (!present) continue;
    int reached = 0;  // the last sample some feasible sequence reaches
    for (int i = 0; i + 1 < dp.n; ++i) {
      const double dt = times[size_t(i) + 1] - times[size_t(i)];
      bool any = false;
      for (int k = 0; k < dp.spins; ++k) {
        for (int j = 0; j < 8; ++j) {
          const size_t from = dp.id(i, k, j);
          if (dp.cost[from] == kInf) continue;
          for (int dk = -1; dk <= 1; ++dk) {
            if (dp.spins < 3 && dk != 0) continue;
            const int k2 = (k + dk + dp.spins) % dp.spins;
            Vector6d q2 = Vector6d::Zero();
            double jump;
            const int j2 = nearest_solution(dp.solutions[size_t(i + 1) * dp.spins + k2], dp.q[from], q2, jump);
            if (j2 < 0 || jump > request.jump_tol_rad) continue;
            const Vector6d dq = q2 - dp.q[from];
            if ((dq.cwiseAbs() / dt - vmax).maxCoeff() >= 0) continue;  // rule 4 on this step
            if (!feasible(i + 1, k2, j2)) continue;
            const size_t to = dp.id(i + 1, k2, j2);
            const double c = dp.cost[from] + dq.norm();
            if (c < dp.cost[to]) {
              dp.cost[to] = c;
              dp.back[to] = k * 8 + j;
              dp.q[to] = q2;
              any = true;
            }
          }
        }
      }
      if (!any) break;
      reached = i + 1;
    }
    // The cheapest state at the last sample reached, traced back to the start.
    int best = -1;
    for (int s = 0; s < dp.spins * 8; ++s) {
      const size_t id = dp.id(reached, s / 8, s % 8);
      if (dp.cost[id] < kInf && (best < 0 || dp.cost[id] < dp.cost[dp.id(reached, best / 8, best % 8)])) best = s;
    }
    PostureTrack tr;
    tr.start_label = label;
    const Vector6d nan = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
    tr.q.assign(size_t(dp.n), nan);
    tr.tau.assign(size_t(dp.n), nan);
    tr.spin.assign(size_t(dp.n), std::numeric_limits<double>::quiet_NaN());
    tr.verdicts.assign(size_t(dp.n), SampleVerdict{});
    int k_last = 0;
    Vector6d prev = Vector6d::Zero();
    if (best >= 0) {
      int s = best;
      for (int i = reached; i >= 0; --i) {
        tr.q[size_t(i)] = dp.q[dp.id(i, s / 8, s % 8)];
        tr.spin[size_t(i)] = spin_of(i, s / 8);
        s = dp.back[dp.id(i, s / 8, s % 8)];
      }
      k_last = best / 8;
      prev = tr.q[size_t(reached)];
    } else {
      // No feasible start: follow the label's first solution with the nominal spin.
      reached = 0;
      for (int k = 0; k < dp.spins && best < 0; ++k) {
        const IkSolutions& s0 = dp.solutions[size_t(k)];
        for (int j = 0; j < s0.count; ++j)
          if (s0[j].label == label) {
            best = k * 8 + j;
            k_last = k;
            prev = s0[j].q;
            break;
          }
      }
      tr.q[0] = prev;
      tr.spin[0] = spin_of(0, k_last);
    }
    // Past the last feasible sample: keep the spin and follow by continuity, as for a fixed
    // spin, so the report says where and why the posture fails.
    for (int i = reached + 1; i < dp.n; ++i) {
      Vector6d q = Vector6d::Zero();
      double jump;
      tr.spin[size_t(i)] = spin_of(i, k_last);
      if (nearest_solution(dp.solutions[size_t(i) * dp.spins + k_last], prev, q, jump) < 0) {
        tr.verdicts[size_t(i)].rules |= kRuleReach;
        continue;
      }
      if (jump > request.jump_tol_rad) tr.verdicts[size_t(i)].rules |= kRuleReach;
      tr.q[size_t(i)] = prev = q;
    }
    for (int i = 0; i < dp.n; ++i)
      if (tr.q[size_t(i)].allFinite()) checker.check(tr.q[size_t(i)], tr.verdicts[size_t(i)], tr.tau[size_t(i)]);
    finish_track(ctx.robot, times, tr);
    tracks.push_back(std::move(tr));
  }
  return tracks;
}

}  // namespace weldcpp
