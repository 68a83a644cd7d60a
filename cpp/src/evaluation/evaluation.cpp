// Feasibility engine, fixed torch spin: every posture at the first sample, tracked by the
// nearest IK solution (continuity, not labels: three-parallel-axes arms can be cuspidal,
// spec/robots.md), checked at every sample.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "evaluation/evaluation_sample.hpp"
#include "weldcpp/parallel.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

using namespace evaluation_detail;

namespace evaluation_detail {

std::vector<Pose> in_base_frame(const std::vector<Pose>& poses, const Pose& base) {
  const Pose inv = base.inverse();
  std::vector<Pose> out(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) out[i] = inv * poses[i];
  return out;
}

void check_path(const std::vector<Pose>& poses, const std::vector<double>& times) {
  if (poses.empty()) throw std::invalid_argument("poses: the path has no sample");
  if (times.size() != poses.size())
    throw std::invalid_argument("times: expected " + std::to_string(poses.size()) + " values (one per pose), got " +
                                std::to_string(times.size()));
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      throw std::invalid_argument("times: expected strictly increasing values, but times[" + std::to_string(i) +
                                  "] = " + std::to_string(times[i]) + " <= times[" + std::to_string(i - 1) + "]");
}

size_t seed_sample(const std::vector<IkSolutions>& solutions, const std::vector<Pose>& local) {
  if (solutions[0].count > 0) return 0;
  size_t best = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < solutions.size(); ++i) {
    const double d = local[i].translation().norm();
    if (solutions[i].count > 0 && d < nearest) {
      nearest = d;
      best = i;
    }
  }
  return best;
}

}  // namespace evaluation_detail

void finish_track(const Robot& robot, const std::vector<double>& t, PostureTrack& track, RobotData& data,
                  const Pose& base, TorqueModel torque_model, const std::vector<int>* pieces,
                  bool dynamic_torques) {
  const size_t n = track.q.size();
  const Vector6d nan = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  auto ok = [&](size_t i) { return track.q[i].allFinite(); };
  auto joined = [&](size_t i, size_t j) { return !pieces || (*pieces)[i] == (*pieces)[j]; };
  track.qd.assign(n, nan);
  // spec/welding.md: joint speeds are finite differences of joint positions over time;
  // central where both neighbours are tracked, one-sided otherwise.
  for (size_t i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    const bool prev = i > 0 && ok(i - 1) && joined(i - 1, i), next = i + 1 < n && ok(i + 1) && joined(i, i + 1);
    if (prev && next)
      track.qd[i] = (track.q[i + 1] - track.q[i - 1]) / (t[i + 1] - t[i - 1]);
    else if (next)
      track.qd[i] = (track.q[i + 1] - track.q[i]) / (t[i + 1] - t[i]);
    else if (prev)
      track.qd[i] = (track.q[i] - track.q[i - 1]) / (t[i] - t[i - 1]);
    else
      track.qd[i] = Vector6d::Zero();  // a single tracked sample does not move
  }
  for (size_t i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    int worst;
    const double r = track.qd[i].cwiseAbs().cwiseQuotient(robot.speed_limits()).maxCoeff(&worst);
    if (r >= 1.0) {
      track.verdicts[i].rules |= kRuleSpeed;
      track.verdicts[i].speed_joint = std::int8_t(worst);
    }
  }
  // issue 15: accelerations on the same samples, then the dynamic torques; with the dynamic
  // model, rule 5 is judged on them (SampleChecker left it to this step).
  joint_accelerations(track.q, t, track.qdd);
  const bool dynamics = dynamic_torques || torque_model == TorqueModel::kDynamic;
  // Not computed: left empty (PostureTrack::tau_dyn), not n rows of NaN to fill and copy.
  if (dynamics)
    track.tau_dyn.assign(n, nan);
  else
    track.tau_dyn.clear();
  for (size_t i = 0; i < n && dynamics; ++i) {
    if (!ok(i)) continue;
    track.tau_dyn[i] = inverse_dynamics(robot, data, track.q[i], track.qd[i], track.qdd[i], base);
    if (torque_model != TorqueModel::kDynamic) continue;
    SampleVerdict& v = track.verdicts[i];
    v.rules &= std::uint8_t(~kRuleTorque);
    v.torque_joint = -1;
    int worst;
    if (track.tau_dyn[i].cwiseAbs().cwiseQuotient(robot.torque_limits()).maxCoeff(&worst) >= 1.0) {
      v.rules |= kRuleTorque;
      v.torque_joint = std::int8_t(worst);
    }
  }
  // The longest contiguous feasible interval.
  int feasible = 0, run_start = -1;
  track.interval_begin = track.interval_end = -1;
  for (size_t i = 0; i < n; ++i) {
    if (track.verdicts[i].feasible()) {
      ++feasible;
      if (run_start >= 0 && !joined(i - 1, i)) run_start = -1;  // a new piece
      if (run_start < 0) run_start = int(i);
      if (track.interval_begin < 0 || int(i) - run_start > track.interval_end - track.interval_begin) {
        track.interval_begin = run_start;
        track.interval_end = int(i);
      }
    } else {
      run_start = -1;
    }
  }
  track.feasible_fraction = double(feasible) / double(n);
  // Figures over the interval (or every tracked sample when nothing is feasible).
  size_t b = 0, e = n - 1;
  if (track.interval_begin >= 0) {
    b = size_t(track.interval_begin);
    e = size_t(track.interval_end);
  }
  double qd_sum = 0, tau_sum = 0, dyn_sum = 0;
  int count = 0;
  track.qd_max_pct = track.tau_max_pct = track.tau_dyn_max_pct = 0;
  track.tau_diff_max_nm = track.tau_diff_max_pct = 0;
  for (size_t i = b; i <= e; ++i) {
    if (!ok(i)) continue;
    const Vector6d qd = track.qd[i].cwiseAbs().cwiseQuotient(robot.speed_limits()) * 100.0;
    const Vector6d tau = track.tau[i].cwiseAbs().cwiseQuotient(robot.torque_limits()) * 100.0;
    qd_sum += qd.sum();
    tau_sum += tau.sum();
    ++count;
    int j;
    if (qd.maxCoeff(&j) > track.qd_max_pct || track.qd_max_joint < 0) {
      track.qd_max_pct = qd[j];
      track.qd_max_joint = j;
    }
    if (tau.maxCoeff(&j) > track.tau_max_pct || track.tau_max_joint < 0) {
      track.tau_max_pct = tau[j];
      track.tau_max_joint = j;
    }
    if (!dynamics) continue;
    const Vector6d dyn = track.tau_dyn[i].cwiseAbs().cwiseQuotient(robot.torque_limits()) * 100.0;
    dyn_sum += dyn.sum();
    if (dyn.maxCoeff(&j) > track.tau_dyn_max_pct || track.tau_dyn_max_joint < 0) {
      track.tau_dyn_max_pct = dyn[j];
      track.tau_dyn_max_joint = j;
    }
    const Vector6d diff = (track.tau_dyn[i] - track.tau[i]).cwiseAbs();
    track.tau_diff_max_nm = std::max(track.tau_diff_max_nm, diff.maxCoeff());
    const Vector6d diff_pct = diff.cwiseQuotient(robot.torque_limits()) * 100.0;
    if (diff_pct.maxCoeff(&j) > track.tau_diff_max_pct || track.tau_diff_max_joint < 0) {
      track.tau_diff_max_pct = diff_pct[j];
      track.tau_diff_max_joint = j;
    }
  }
  track.qd_mean_pct = count ? qd_sum / (count * kDof) : 0.0;
  track.tau_mean_pct = count ? tau_sum / (count * kDof) : 0.0;
  track.tau_dyn_mean_pct = count ? dyn_sum / (count * kDof) : 0.0;
}

namespace {

// A posture's track before it is followed: n samples, none tracked or flagged yet.
void start_track(PostureLabel label, size_t n, PostureTrack& tr) {
  const Vector6d nan = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  tr.start_label = label;
  tr.q.assign(n, nan);
  tr.tau.assign(n, nan);
  tr.verdicts.assign(n, SampleVerdict{});
}

// Each of `count` postures followed by follow(p, checker, track): postures are independent,
// split over the cores, each thread with its own workspace.
template <class Follow>
std::vector<PostureTrack> follow_postures(const EvaluationContext& ctx, const Pose& base,
                                          const EvaluationRequest& request, int count, Follow&& follow) {
  std::vector<PostureTrack> tracks(static_cast<size_t>(count));
  parallel_for(
      std::ptrdiff_t(tracks.size()),
      [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
        SampleChecker checker(ctx, base, request);
        for (std::ptrdiff_t p = begin; p < end; ++p) follow(int(p), checker, tracks[size_t(p)]);
      },
      1, request.threads);
  return tracks;
}

// The IK solutions of a path's samples, solved in order only as far as some posture asks.
// A screening (EvaluationRequest::whole_seam) follows each posture from the first sample to
// its first failure, which is mostly within a few samples (issue 11: the closest-parameter
// search's candidates mostly collide at the first one), so solving every sample up front
// was most of a screen's time. Postures ask from their threads: the solved prefix grows
// under a lock and is read without one below `solved_`, which is published after the
// solutions it covers. Each sample is solved once, by the same IkSolver::solve as
// evaluate_path's up-front loop: the same solutions.
class SolvedPrefix {
 public:
  SolvedPrefix(const IkSolver& ik, const std::vector<Pose>& local, const std::atomic<bool>* stop)
      : ik_(ik), local_(local), stop_(stop), solutions_(local.size()) {}

  const IkSolutions& at(size_t i) {
    if (i >= solved_.load(std::memory_order_acquire)) {
      std::lock_guard<std::mutex> lock(mutex_);
      for (size_t k = solved_.load(std::memory_order_relaxed); k <= i; ++k) {
        poll_stop(stop_);
        ik_.solve(local_[k], solutions_[k]);
        solved_.store(k + 1, std::memory_order_release);
      }
    }
    return solutions_[i];
  }

 private:
  const IkSolver& ik_;
  const std::vector<Pose>& local_;
  const std::atomic<bool>* stop_;
  std::vector<IkSolutions> solutions_;
  std::atomic<size_t> solved_{0};
  std::mutex mutex_;
};

// Screening (EvaluationRequest::whole_seam): posture p of the first sample, from there up
// to its first failure of rules 0, 1, 2, 3 or 5; every later sample is flagged rule 1.
void screen_posture(const Robot& robot, SolvedPrefix& solutions, int p, const std::vector<double>& times,
                    const EvaluationRequest& request, SampleChecker& checker, PostureTrack& tr) {
  const size_t n = times.size();
  start_track(solutions.at(0)[p].label, n, tr);
  const std::uint8_t stop = kRuleLimit | kRuleReach | kRuleCollision | kRuleSingular | kRuleTorque;
  Vector6d q = start_within_limits(robot, solutions.at(0)[p].q);
  for (size_t i = 0; i < n; ++i) {
    double jump = 0;
    const Vector6d prev = q;
    if (i > 0 && (nearest_solution(solutions.at(i), prev, q, jump) < 0 || jump > request.jump_tol_rad)) {
      if (jump > request.jump_tol_rad) checker.flag_jump(prev, tr.verdicts[i]);  // (not when unreachable)
      for (size_t k = i; k < n; ++k) tr.verdicts[k].rules |= kRuleReach;
      break;
    }
    tr.q[i] = q;
    checker.check(q, tr.verdicts[i], tr.tau[i]);
    if (tr.verdicts[i].rules & stop) {
      for (size_t k = i + 1; k < n; ++k) tr.verdicts[k].rules |= kRuleReach;
      break;
    }
  }
  checker.finish(times, tr);
}

// One posture (solution p at the seed sample) followed along the path and checked. It
// starts within the joint limits where a turn of the IK's angle is (start_within_limits);
// from there the unwrapped angles are followed, and rule 0 judges them as they are.
void track_posture(const Robot& robot, const std::vector<IkSolutions>& solutions, size_t seed, int p,
                   const std::vector<double>& times, const EvaluationRequest& request, SampleChecker& checker,
                   PostureTrack& tr) {
  const size_t n = solutions.size();
  start_track(solutions[seed][p].label, n, tr);
  tr.q[seed] = start_within_limits(robot, solutions[seed][p].q);
  // Followed from the seed to the end, then from the seed back to the start.
  for (const int dir : {+1, -1}) {
    Vector6d prev = tr.q[seed];
    for (long i = long(seed) + dir; i >= 0 && i < long(n); i += dir) {
      Vector6d q = Vector6d::Zero();
      double jump;
      if (nearest_solution(solutions[size_t(i)], prev, q, jump) < 0) {
        tr.verdicts[size_t(i)].rules |= kRuleReach;  // unreachable: tracking resumes from `prev`
        continue;
      }
      if (jump > request.jump_tol_rad) checker.flag_jump(prev, tr.verdicts[size_t(i)]);  // branch change
      tr.q[size_t(i)] = prev = q;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (!tr.q[i].allFinite()) continue;
    checker.check(tr.q[i], tr.verdicts[i], tr.tau[i]);
  }
  checker.finish(times, tr);
}

}  // namespace

std::vector<PostureTrack> evaluate_path(const EvaluationContext& ctx, const std::vector<Pose>& poses,
                                        const std::vector<double>& times, const Pose& base,
                                        const EvaluationRequest& request) {
  require_request(request);
  require_pose(base, "base_pose");
  require_path(poses, times);
  const size_t n = poses.size();
  const std::vector<Pose> local = in_base_frame(poses, base);
  if (request.whole_seam) {
    SolvedPrefix solutions(ctx.ik, local, request.stop);
    return follow_postures(ctx, base, request, solutions.at(0).count, [&](int p, SampleChecker& checker,
                                                                          PostureTrack& tr) {
      screen_posture(ctx.robot, solutions, p, times, request, checker, tr);
    });
  }
  // IK once per sample, shared by every posture.
  std::vector<IkSolutions> solutions(n);
  for (size_t i = 0; i < n; ++i) {
    poll_stop(request.stop);
    ctx.ik.solve(local[i], solutions[i]);
  }

  const size_t seed = seed_sample(solutions, local);
  return follow_postures(ctx, base, request, solutions[seed].count, [&](int p, SampleChecker& checker,
                                                                        PostureTrack& tr) {
    track_posture(ctx.robot, solutions, seed, p, times, request, checker, tr);
  });
}

}  // namespace weldcpp
