// Feasibility engine, free torch spin (spec/welding.md: without the camera constraint the
// spin about the wire is a redundancy the evaluation may choose). Dynamic programming over
// (sample, spin, IK solution); the IK solution is followed by continuity.
//
// Candidate spins (spec/welding.md, "Posture ranking and the free spin"): a grid every
// spin_step_deg, plus the exact front and behind spins of the path, so that the constant
// kept-camera sequences are among the sequences the DP chooses from. A transition may turn
// the torch by at most one step between samples.
//
// Spins are counted against a frame that does not turn with the path: the nominal
// ("front") frames turn about the wire as the travel direction turns (on an arc), so grid
// candidate k at sample i is the nominal pose turned by k * step - drift_i, drift_i the
// nominal frames' accumulated turn about the wire; its heading is k * step. The exact
// front and behind candidates have the headings drift_i and drift_i + pi.
//
// Objectives (EvaluationRequest::spin_objective). Per starting posture (the IK label where
// its run starts), the DP keeps for every state the best run ending there:
// - kLongestRun: transitions keep every rule, speed included (the step's joint speeds),
//   and the run is the longest, then the least joint motion; a seam that is only partly
//   weldable (cases 1 and 2) gets its longest weldable part.
// - kLowestSpeedRatio (criterion 3, spec/welding.md): speed is not a failure there, since
//   v_max rescales the travel speed. Transitions keep rules 0, 1, 2, 3 and 5; the run is the
//   longest, then the one whose largest step speed ratio max_j |dq_j / dt| / qd_j_max is
//   the lowest (a bottleneck path: exact, as the peak only grows along a run), then the
//   least joint motion. That last tie-break is not exact: a state keeps only its lowest
//   peak so far, and when a later, larger step becomes the peak of both runs, the dropped
//   one may have moved less (tests/test_free_spin_runs.py, KNOWN_TIES: joint motion within
//   a few per cent, peak and length exact). Exact would need every (peak, motion) Pareto
//   pair per state.
// Step speeds are forward differences between consecutive samples; the reported speeds
// (finish_track) are central differences within the run, a weighted mean of the two
// adjacent steps, and one-sided at its ends (the run is a piece of its own), so a run the
// DP keeps under the limit is under it in the report too.
//
// Rule 0 (joint position limits, spec/robots.md) depends on the unwrapped angle, not on the
// state: a state's angles are those of the run that reached it, which another run may reach
// a whole turn apart. So the DP checks it on the angles it carries, not in the state memo:
// a run starts at a state only where its angles (start_within_limits, as the fixed spin's
// seed) are within the limits, and a step is taken only to angles within them (after
// step_to's cache, which holds what depends on the angles modulo 2 pi). A state keeps one
// run, so of two runs reaching it a turn apart only the better-ranked one goes on, and it
// may meet a limit the other would not have: with limited joints the longest run is the
// longest among those the DP keeps, not proven the longest. The returned track is judged on
// rule 0 like every other (SampleChecker::check, below). With continuous joints (the
// paper's arms) the check never fails and the DP is unchanged.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "evaluation/evaluation_sample.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

using namespace evaluation_detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Dp {
  int n = 0, grid = 0, spins = 0;  // spins = grid + 2: the grid, then exact front and behind
  // Solutions per (sample, spin): 8 for the closed forms, 16 for a general arm (IkSolver).
  int slots = 8;
  double step = 0;
  std::vector<double> drift;
  std::vector<IkSolutions> solutions;  // [sample * spins + spin]
  std::vector<std::uint8_t> state;     // memo of rules 2, 3, 5 (see feasible below)
  // Per state [(sample * spins + spin) * slots + solution], the best run ending there: its
  // first sample (earlier is longer, hence better), its peak step speed ratio (lowest
  // objective only), then its joint motion.
  std::vector<int> start;
  std::vector<double> peak, cost;
  std::vector<int> back;    // predecessor (spin * slots + solution), -1 where the run starts
  std::vector<Vector6d> q;  // unwrapped joint angles along the run
  // The candidates within one step of each (sample, spin): next_spins, listed once.
  std::vector<std::array<int, 6>> next;
  std::vector<std::int8_t> next_count;
  // Per state and candidate c of `next`: where the step goes, asked once over all the
  // passes of bound and prune (a label takes 5.5 on average over the cases' seams): the
  // solution followed by continuity, kNoStep where none is or rules 1 or 4 reject the step
  // (both depend on the joint angles modulo 2 pi only: a state's q differs from one pass to
  // the next by whole turns at most, as it is the same IK solution unwrapped), kUnasked.
  static constexpr std::int8_t kUnasked = -2, kNoStep = -1;
  std::vector<std::int8_t> step_to;

  size_t id(int i, int k, int j) const { return (size_t(i) * spins + k) * slots + j; }
  // The sample, spin and solution of a state id (the inverse of id()).
  int sample_of(size_t id) const { return int(id / slots / size_t(spins)); }
  int spin_of(size_t id) const { return int(id / slots % size_t(spins)); }
  int solution_of(size_t id) const { return int(id % slots); }
  const IkSolutions& at(int i, int k) const { return solutions[size_t(i) * spins + k]; }
  double heading(int i, int k) const {
    return k < grid ? k * step : drift[size_t(i)] + (k == grid ? 0.0 : M_PI);
  }
  // The turn about tool z applied to the nominal pose of sample i.
  double spin(int i, int k) const { return heading(i, k) - drift[size_t(i)]; }
  // Is the run (start s, peak p, motion c) better than what state `id` holds?
  bool better(size_t id, int s, double p, double c) const {
    if (s != start[id]) return s < start[id];
    if (p != peak[id]) return p < peak[id];
    return c < cost[id];
  }
  size_t slot(int i, int k) const { return size_t(i) * spins + k; }
  // The candidates at sample i + 1 within one step of candidate k at sample i.
  int next_spins(int i, int k, std::array<int, 6>& out) const {
    int count = 0;
    const double h = heading(i, k), tol = step * (1 + 1e-9);
    auto add = [&](int k2) {
      if (std::abs(std::remainder(heading(i + 1, k2) - h, 2 * M_PI)) > tol) return;
      for (int c = 0; c < count; ++c)
        if (out[size_t(c)] == k2) return;
      out[size_t(count++)] = k2;
    };
    const int k0 = int(std::floor(h / step));
    for (int d = -1; d <= 2; ++d) add(((k0 + d) % grid + grid) % grid);
    add(grid);
    add(grid + 1);
    return count;
  }
};

}  // namespace

std::vector<PostureTrack> evaluate_path_free_spin(const EvaluationContext& ctx, const std::vector<Pose>& poses,
                                                  const std::vector<double>& times, const Pose& base,
                                                  const EvaluationRequest& request) {
  require_request(request);
  require_pose(base, "base_pose");
  require_path(poses, times);
  require_free_spin_size(poses.size(), request.spin_step_deg);
  const bool lowest_ratio = request.spin_objective == SpinObjective::kLowestSpeedRatio;
  const std::vector<Pose> local = in_base_frame(poses, base);
  Dp dp;
  dp.n = int(poses.size());
  dp.slots = ctx.ik.max_solutions();
  const int S = dp.slots;
  dp.grid = int(std::ceil(360.0 / request.spin_step_deg - 1e-9));
  dp.spins = dp.grid + 2;
  dp.step = 2 * M_PI / dp.grid;
  dp.drift.assign(size_t(dp.n), 0.0);
  for (int i = 1; i < dp.n; ++i) {
    const Eigen::Matrix3d M = poses[size_t(i) - 1].linear().transpose() * poses[size_t(i)].linear();
    dp.drift[size_t(i)] = dp.drift[size_t(i) - 1] + std::atan2(M(1, 0), M(0, 0));
  }
  dp.solutions.resize(size_t(dp.n) * dp.spins);
  auto target = [&](int i, int k) -> Pose {
    return local[size_t(i)] * Eigen::AngleAxisd(dp.spin(i, k), Eigen::Vector3d::UnitZ());
  };
  // A general arm's IK is some 50 times a closed form's, and most spin candidates put the
  // torch into the workpiece, which rule 2 refuses at any joint angles. So a general arm's
  // postures are defined on the candidates where its tool body (ToolBody: the last link,
  // the flange, the torch) is clear of the scene (issue 26): elsewhere ("blocked") no state
  // is feasible, the IK is left unsolved, and a posture label found only there is not
  // reported; one without a feasible run is followed from its first unblocked candidate.
  // No run starts, passes or ends differently. The postures followed outside their runs
  // solve a blocked candidate's IK when they get there (`solved`). The reference path
  // solves every candidate and finds the blocked ones by its plain check of the robot
  // (a tool-body pair with the scene), so that both paths give the same postures. The
  // closed forms, cheap, keep every candidate.
  const bool general_in_scene = ctx.ik.family() == IkFamily::General && request.check_collisions && ctx.scene &&
                                ctx.collision_model;
  const bool skip_blocked = general_in_scene && !request.collision.reference;
  const ToolBody tool = skip_blocked ? tool_body(ctx.robot, *ctx.collision_model) : ToolBody{};
  std::vector<std::uint8_t> unsolved(dp.solutions.size(), 0), blocked(dp.solutions.size(), 0);
  std::unique_ptr<CollisionData> plain_data;
  CheckRequest plain = request.collision;
  plain.report = Report::All;
  CheckResult plain_result;
  std::vector<int> body_of_link(ctx.robot.links().size(), -1);
  if (general_in_scene && !skip_blocked) {
    plain_data = std::make_unique<CollisionData>(ctx.robot, *ctx.collision_model);
    for (const RobotShape& shape : ctx.collision_model->shapes()) body_of_link[size_t(shape.link)] = shape.body;
  }
  for (int i = 0; i < dp.n; ++i) {
    poll_stop(request.stop);
    for (int k = 0; k < dp.spins; ++k) {
      const size_t c = dp.slot(i, k);
      const Pose t = target(i, k);
      if (skip_blocked && tool_body_offends(*ctx.scene, *ctx.collision_model, tool, base * t, request.collision)) {
        unsolved[c] = blocked[c] = 1;  // no solution listed (count 0) until asked
        continue;
      }
      ctx.ik.solve(t, dp.solutions[c]);
      if (plain_data && dp.solutions[c].count > 0) {  // the reference path: is a tool-body pair in contact?
        check(*ctx.scene, ctx.robot, *ctx.collision_model, *plain_data, dp.solutions[c][0].q, base, plain, plain_result);
        for (const CollisionPair& p : plain_result.pairs)
          if (p.object >= 0 && body_of_link[size_t(p.link)] == kDof) blocked[c] = 1;
      }
    }
  }
  auto solved = [&](int i, int k) -> const IkSolutions& {
    if (unsolved[dp.slot(i, k)]) {
      unsolved[dp.slot(i, k)] = 0;
      ctx.ik.solve(target(i, k), dp.solutions[dp.slot(i, k)]);
    }
    return dp.at(i, k);
  };
  const size_t states = size_t(dp.n) * dp.spins * S;
  dp.state.assign(states, 0);
  const int never = std::numeric_limits<int>::max();
  dp.start.assign(states, never);
  dp.peak.assign(states, kInf);
  dp.cost.assign(states, kInf);
  dp.back.assign(states, -1);
  dp.q.resize(states);
  dp.next.resize(size_t(dp.n) * dp.spins);
  dp.next_count.assign(size_t(dp.n) * dp.spins, 0);
  for (int i = 0; i + 1 < dp.n; ++i)
    for (int k = 0; k < dp.spins; ++k)
      dp.next_count[dp.slot(i, k)] = std::int8_t(dp.next_spins(i, k, dp.next[dp.slot(i, k)]));
  dp.step_to.assign(states * 6, Dp::kUnasked);

  SampleChecker checker(ctx, base, request);
  // The DP needs a yes or no per state, memoised (SampleChecker::search_feasible: the
  // singularity rule, then the collision query, then the static torques). (Checking
  // collisions lazily, only on the best run of an optimistic pass, was tried: on the cases'
  // seams the best runs keep meeting new colliding states, and it costs more passes than it
  // saves.)
  enum : std::uint8_t { kUnknown = 0, kFeasible = 1, kInfeasible = 2 };
  // Each (spin, posture label) keeps its own SearchMemo: the DP asks a state's neighbours
  // one sample on at the same spin and label, a little way off in joint space, where the
  // pair that collided is likely to collide still (and is often proven to without a
  // query), most pairs are still proven clear (with no pair to ask, no forward kinematics
  // run), and the bounds of the holding torques and the singularity distances prove most
  // states within the torque limits and clear of the singular families without computing.
  std::vector<SearchMemo> memos(size_t(dp.spins) * S);
  auto feasible = [&](int i, int k, int j) {
    std::uint8_t& s = dp.state[dp.id(i, k, j)];
    if (s == kUnknown) {
      const IkSolution& sol = dp.at(i, k)[j];
      s = checker.search_feasible(sol.q, &memos[size_t(k) * S + sol.label]) ? kFeasible : kInfeasible;
    }
    return s == kFeasible;
  };
  const Vector6d& vmax = ctx.robot.speed_limits();

  // The states of each label, in (sample, spin, solution) order: a pass visits only these
  // (as possible starts) and the states its runs reach, not the whole grid, and resets only
  // what it touched.
  std::vector<std::vector<size_t>> label_states(size_t(dp.slots));
  for (int i = 0; i < dp.n; ++i)
    for (int k = 0; k < dp.spins; ++k)
      if (!blocked[dp.slot(i, k)])
        for (int j = 0; j < dp.at(i, k).count; ++j) label_states[dp.at(i, k)[j].label].push_back(dp.id(i, k, j));
  std::vector<size_t> touched, reached, reached_next, order;

  std::vector<PostureTrack> tracks;
  for (PostureLabel label = 0; label < S; ++label) {
    const std::vector<size_t>& mine = label_states[label];
    if (mine.empty()) continue;
    // The label's first appearance (any spin): where the posture is followed from when it
    // has no feasible run at all.
    const int first = dp.sample_of(mine.front()), first_k = dp.spin_of(mine.front()),
              first_j = dp.solution_of(mine.front());
    // Runs start at any feasible state of this label and grow by the transitions the
    // objective allows; the best run over all states wins.
    int best_i = -1, best_s = 0;
    auto beats_best = [&](int i, size_t id) {
      if (best_i < 0) return true;
      const size_t b = dp.id(best_i, best_s / S, best_s % S);
      const int len = i - dp.start[id], best_len = best_i - dp.start[b];
      if (len != best_len) return len > best_len;
      if (dp.peak[id] != dp.peak[b]) return dp.peak[id] < dp.peak[b];
      return dp.cost[id] < dp.cost[b];
    };
    // One pass of the DP whose runs start no later than sample last_start. At each sample it
    // visits, in (spin, solution) order as the plain loop over every state would, the
    // label's states (possible starts) and the states reached from the previous sample; the
    // plain loop does nothing at the others.
    auto pass = [&](int last_start) {
      for (const size_t id : touched) {
        dp.start[id] = never;
        dp.peak[id] = dp.cost[id] = kInf;
        dp.back[id] = -1;
      }
      touched.clear();
      reached.clear();
      best_i = -1;
      best_s = 0;
      size_t cursor = 0;  // into mine
      for (int i = 0; i < dp.n; ++i) {
        order.assign(reached.begin(), reached.end());
        const bool may_start = request.whole_seam ? i == 0 : i <= last_start;
        const size_t end_of_i = size_t(i + 1) * size_t(dp.spins) * S;
        for (; cursor < mine.size() && mine[cursor] < end_of_i; ++cursor)
          if (may_start && dp.start[mine[cursor]] == never) order.push_back(mine[cursor]);
        std::sort(order.begin(), order.end());
        reached_next.clear();
        bool alive = false;  // a run reaches sample i (whole_seam: a run from the first sample)
        for (const size_t id : order) {
          const int k = dp.spin_of(id), j = dp.solution_of(id);
          if (dp.start[id] == never) {  // a start of this label (order holds no other unreached state)
            const Vector6d q0 = start_within_limits(ctx.robot, dp.at(i, k)[j].q);
            if (limit_violation(ctx.robot, q0) >= 0 || !feasible(i, k, j)) continue;
            dp.start[id] = i;
            dp.peak[id] = dp.cost[id] = 0.0;
            dp.back[id] = -1;
            dp.q[id] = q0;
            touched.push_back(id);
          }
          alive = true;
          if (beats_best(i, id)) {
            best_i = i;
            best_s = k * S + j;
          }
          if (i + 1 == dp.n) continue;
          const double dt = times[size_t(i) + 1] - times[size_t(i)];
          const std::array<int, 6>& next = dp.next[dp.slot(i, k)];
          for (int c = 0; c < dp.next_count[dp.slot(i, k)]; ++c) {
            const int k2 = next[size_t(c)];
            std::int8_t& step_to = dp.step_to[id * 6 + size_t(c)];
            if (step_to == Dp::kNoStep) continue;
            Vector6d q2 = Vector6d::Zero();
            int j2 = step_to;
            if (step_to == Dp::kUnasked) {
              double jump;
              j2 = nearest_solution(dp.at(i + 1, k2), dp.q[id], q2, jump);
              if (j2 < 0 || jump > request.jump_tol_rad) {  // rule 1 on this step
                step_to = Dp::kNoStep;
                continue;
              }
            } else {
              q2 = unwrap_near(dp.at(i + 1, k2)[j2].q, dp.q[id]);  // as nearest_solution unwraps it
            }
            const Vector6d dq = q2 - dp.q[id];
            const double ratio = (dq.cwiseAbs() / dt).cwiseQuotient(vmax).maxCoeff();
            if (!lowest_ratio && ratio >= 1.0) {  // rule 4 on this step
              step_to = Dp::kNoStep;
              continue;
            }
            step_to = std::int8_t(j2);
            if (limit_violation(ctx.robot, q2) >= 0) continue;  // rule 0 on this step (not cached: see the top)
            const double p = lowest_ratio ? std::max(dp.peak[id], ratio) : 0.0;
            const size_t to = dp.id(i + 1, k2, j2);
            const double cst = dp.cost[id] + dq.norm();
            if (!dp.better(to, dp.start[id], p, cst) || !feasible(i + 1, k2, j2)) continue;
            if (dp.start[to] == never) {
              reached_next.push_back(to);
              touched.push_back(to);
            }
            dp.start[to] = dp.start[id];
            dp.peak[to] = p;
            dp.cost[to] = cst;
            dp.back[to] = k * S + j;
            dp.q[to] = q2;
          }
        }
        reached.swap(reached_next);
        if ((request.whole_seam || i >= last_start) && !alive) break;  // no run gets further
      }
    };
    // Bound and prune (issue 11). Most states of a spin grid collide with the workpiece, and
    // the plain DP checks every one of them as a possible start. But the best run is the
    // longest: with a run of length L known to exist, a run starting after sample n-1-L
    // cannot be the best. So a pass admits only the starts up to n-1-lb for a guessed lb;
    // if it finds a run of length >= lb, every run that could beat it was admitted, and its
    // result is the plain DP's, ties included (a pruned run starts later, so it is worse
    // at every state it shares with an admitted run and never displaces one). Otherwise
    // the found length (a real run) or half the guess is the next lb. The first guess is
    // the whole seam; states checked once stay memoised across the passes. The reference
    // path (CheckRequest::reference, for the tests) runs the plain DP: one pass, lb = 0.
    int lb = request.whole_seam || request.collision.reference ? 0 : dp.n - 1;
    while (true) {
      pass(dp.n - 1 - lb);
      const int found = best_i < 0 ? -1 : best_i - dp.start[dp.id(best_i, best_s / S, best_s % S)];
      if (lb == 0 || found >= lb) break;
      lb = std::max(found, lb / 2);
    }

    PostureTrack tr;
    tr.start_label = label;
    const Vector6d nan = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
    tr.q.assign(size_t(dp.n), nan);
    tr.tau.assign(size_t(dp.n), nan);
    tr.spin.assign(size_t(dp.n), std::numeric_limits<double>::quiet_NaN());
    tr.verdicts.assign(size_t(dp.n), SampleVerdict{});
    int run_begin, run_end, k_begin, k_end;
    if (best_i >= 0) {
      int s = best_s, i = best_i;
      run_end = best_i;
      k_end = best_s / S;
      while (true) {
        tr.q[size_t(i)] = dp.q[dp.id(i, s / S, s % S)];
        tr.spin[size_t(i)] = dp.spin(i, s / S);
        k_begin = s / S;
        const int prev = dp.back[dp.id(i, s / S, s % S)];
        if (prev < 0) break;
        s = prev;
        --i;
      }
      run_begin = i;
    } else {
      run_begin = run_end = first;
      k_begin = k_end = first_k;
      tr.q[size_t(first)] = start_within_limits(ctx.robot, dp.at(first, first_k)[first_j].q);
      tr.spin[size_t(first)] = dp.spin(first, first_k);
    }
    // Outside the run: keep its end candidates and follow by continuity both ways, as for
    // a fixed spin, so the report says where and why the posture fails (whole_seam: left
    // unchecked). A jump ends the following: past it the samples would belong to another
    // posture, whose feasible stretches are not this one's (tests/test_free_spin_runs.py
    // found reported intervals longer than the run, taken from past a jump).
    if (request.whole_seam)
      for (int i = 0; i < dp.n; ++i)
        if (i < run_begin || i > run_end) tr.verdicts[size_t(i)].rules |= kRuleReach;
    for (const int dir : {+1, -1}) {
      if (request.whole_seam) break;
      const int k = dir > 0 ? k_end : k_begin;
      Vector6d prev = tr.q[size_t(dir > 0 ? run_end : run_begin)];
      bool lost = false;
      for (int i = (dir > 0 ? run_end : run_begin) + dir; i >= 0 && i < dp.n; i += dir) {
        Vector6d q = Vector6d::Zero();
        double jump;
        tr.spin[size_t(i)] = dp.spin(i, k);
        if (lost || nearest_solution(solved(i, k), prev, q, jump) < 0) {
          tr.verdicts[size_t(i)].rules |= kRuleReach;
          continue;
        }
        if (jump > request.jump_tol_rad) {
          checker.flag_jump(prev, tr.verdicts[size_t(i)]);
          lost = true;
          continue;
        }
        tr.q[size_t(i)] = prev = q;
      }
    }
    for (int i = 0; i < dp.n; ++i)
      if (tr.q[size_t(i)].allFinite()) checker.check(tr.q[size_t(i)], tr.verdicts[size_t(i)], tr.tau[size_t(i)]);
    // The samples either side of the run are where the DP found no allowed step: the spin
    // would turn more than a grid step, or the joints jump or move too fast across it
    // (rules 1 and 4 of the step, which `pieces` keeps finish() from seeing). Such a sample
    // can pass every rule on its own (issue 26: wrist_offset, case 4's quarter 1.1, P2). The
    // one that names the posture's failure (the sample after the run, or before it where the
    // run ends the seam: weldcpp.evaluation's first failure) is then marked by the reach
    // rule, so that the failure has a rule; the other side is left as it was.
    const int failure_at = run_end + 1 < dp.n ? run_end + 1 : run_begin - 1;
    if (!request.whole_seam && failure_at >= 0 && tr.verdicts[size_t(failure_at)].rules == 0)
      tr.verdicts[size_t(failure_at)].rules |= kRuleReach;
    // The run and what is followed before and after it are three pieces: their speeds are
    // not differenced across (the DP rejected the step from the run's end on, so the
    // outside sample would otherwise flag the run's end), nor does the interval cross them.
    std::vector<int> pieces(size_t(dp.n), 0);
    for (int i = 0; i < dp.n; ++i) pieces[size_t(i)] = i < run_begin ? -1 : i > run_end ? 1 : 0;
    checker.finish(times, tr, &pieces);
    tracks.push_back(std::move(tr));
  }
  return tracks;
}

}  // namespace weldcpp
