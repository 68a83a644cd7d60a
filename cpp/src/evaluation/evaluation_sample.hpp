#pragma once
// Per-sample checks of the feasibility engine shared by the fixed- and free-spin paths:
// rules 0 (joint limits), 3 (singularity), 5 (torque) and 2 (collision) at one
// configuration, and how a tracked posture starts and changes branch.
#include <cmath>
#include <memory>

#include "weldcpp/model/dynamics.hpp"
#include "weldcpp/evaluation/evaluation.hpp"

namespace weldcpp::evaluation_detail {

// x + 2 pi n closest to `ref`, per joint (spec/robots.md: joints are continuous, tracking
// unwraps them).
inline Vector6d unwrap_near(const Vector6d& x, const Vector6d& ref) {
  Vector6d out;
  for (int j = 0; j < kDof; ++j) out[j] = x[j] + 2 * M_PI * std::round((ref[j] - x[j]) / (2 * M_PI));
  return out;
}

// Rule 0 (spec/robots.md "Joint position limits"): the joint furthest outside its position
// limits at q, or -1 when every joint is within them. q is the tracked, unwrapped angle (a
// joint may have turned past pi); no margin: an angle on its limit is within. Continuous
// joints (infinite limits, the paper's arms) never fail.
inline int limit_violation(const Robot& robot, const Vector6d& q) {
  if (!robot.has_position_limits()) return -1;
  int worst = -1;
  double by = 0.0;
  for (int j = 0; j < kDof; ++j) {
    const double out = std::max(robot.position_lower()[j] - q[j], q[j] - robot.position_upper()[j]);
    if (out > by) {
      by = out;
      worst = j;
    }
  }
  return worst;
}

// The angles a posture starts from, at the sample its tracking starts (the seed sample; a
// free-spin run's first sample): IK returns each joint wrapped to (-pi, pi], but a revolute
// joint's range need not lie in that window (a UR's is [-2 pi, 2 pi], and a range like
// [0, 5] holds -2 only as -2 + 2 pi). So a joint whose IK value is outside its limits starts
// from the value + 2 pi or - 2 pi where that is within them (only one of the two can be: the
// value is below the range or above it); else it keeps the IK value, and rule 0 fails there.
// Assumption: a range wider than 2 pi holds an angle within (-pi, pi] at several turns;
// the posture starts from the IK's own (wrapped) value whenever that is within the limits,
// and the other turns are not separate postures (nor tried as starts); a range that misses
// (-3 pi, 3 pi] entirely is not searched further either.
inline Vector6d start_within_limits(const Robot& robot, const Vector6d& q) {
  if (!robot.has_position_limits()) return q;
  Vector6d out = q;
  const Vector6d &lower = robot.position_lower(), &upper = robot.position_upper();
  for (int j = 0; j < kDof; ++j) {
    if (q[j] >= lower[j] && q[j] <= upper[j]) continue;
    const double turned = q[j] + (q[j] < lower[j] ? 2 * M_PI : -2 * M_PI);
    if (turned >= lower[j] && turned <= upper[j]) out[j] = turned;
  }
  return out;
}

// Whether a solution of an arm with this IK can change without meeting a singularity (be
// cuspidal). Not for the two closed-form families: each of their posture branches is a sign
// of a square root whose argument vanishes only on a singular family (ik.hpp), so a tracked
// solution leaves its branch only through a singularity. A jump of theirs away from every
// family is one the samples stepped over: in the default study 30 UR-like postures jump
// from a sample 6.1-13 deg from the elbow family (the arm near its full stretch, where that
// distance changes fast), some also 7-8 deg from the wrist's, to past the stretch; calling
// those cuspidal would be wrong (and would change study.json: they stay "branch change").
// Any other arm (the general solver's) may be cuspidal (spec/robots.md).
inline bool may_be_cuspidal(IkFamily family) {
  return family != IkFamily::SphericalWrist && family != IkFamily::ParallelAxes;
}

// Rule 1 where the tracked solution jumped: no IK solution at this sample lies within the
// jump tolerance of `prev`, the posture's previous tracked sample. For an arm that may be
// cuspidal, with `prev` clear of every singular family (IkSolver::is_singular at the
// request's margin), the solution did not meet a singularity on the way, so the change is
// cuspidal (spec/robots.md, the general IK's last paragraph): the verdict says so
// (SampleVerdict::cuspidal, Python's what = "cuspidal").
inline void flag_branch_change(bool cuspidal_arm, const IkSolver& ik, const Vector6d& prev,
                               double singularity_margin_deg, SampleVerdict& v) {
  v.rules |= kRuleReach;
  v.cuspidal = cuspidal_arm && !ik.is_singular(prev, singularity_margin_deg);
}

// The IK solution nearest to `ref` (max-norm over joints, unwrapped); -1 if none; the first
// of equally near ones. A solution is left as soon as one joint is as far as the nearest so
// far (the free spin's DP asks this at every transition): the same numbers as unwrapping
// it whole, joint by joint as unwrap_near does.
inline int nearest_solution(const IkSolutions& s, const Vector6d& ref, Vector6d& q, double& distance) {
  int best = -1;
  distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < s.count; ++k) {
    const Vector6d& x = s[k].q;
    Vector6d u;
    double d = 0.0;
    int j = 0;
    for (; j < kDof; ++j) {
      u[j] = x[j] + 2 * M_PI * std::round((ref[j] - x[j]) / (2 * M_PI));
      d = std::max(d, std::abs(u[j] - ref[j]));
      if (!(d < distance)) break;
    }
    if (j == kDof) {
      distance = d;
      best = k;
      q = u;
    }
  }
  return best;
}

// |a - b| per joint, each taken modulo 2 pi (the shorter way round): how far the joints
// turned from b to a for anything periodic in them (the torques, the singularity distances).
inline Vector6d turned(const Vector6d& a, const Vector6d& b) {
  Vector6d step;
  for (int j = 0; j < kDof; ++j) step[j] = std::abs(std::remainder(a[j] - b[j], 2 * M_PI));
  return step;
}

// The holding torques at one configuration, kept so that configurations near it can be
// proven within the torque limits without KDL's RNE (the free spin's search, issue 11). The
// proof is gravity_torque_lipschitz's bound: |tau_i(q)| <= |tau_i(q0)| + |g| sum_j L(i, j)
// |q_j - q0_j|, with q - q0 taken modulo 2 pi per joint (the torques are periodic in each
// joint). It only ever says yes: a no is left to RNE, so verdicts are those of RNE itself.
struct TorqueMemo {
  Vector6d q = Vector6d::Zero();
  Vector6d tau_abs = Vector6d::Zero();
  bool known = false;

  // `lipschitz` is |g| L: the bound's matrix for this base's gravity.
  bool proves_within_limits(const Vector6d& at, const Matrix6d& lipschitz, const Vector6d& limits) const {
    if (!known) return false;
    const Vector6d step = turned(at, q);
    // The slack (1e-9 of the limit) covers the rounding of RNE's own sums: a
    // torque this close to its limit is left to RNE.
    return ((tau_abs + lipschitz * step).array() < limits.array() * (1.0 - 1e-9)).all();
  }
  void remember(const Vector6d& at, const Vector6d& tau) {
    q = at;
    tau_abs = tau.cwiseAbs();
    known = true;
  }
};

// The singularity distances at one configuration, kept so that configurations near it can
// be proven clear of every family without computing theirs (issue 11), by the rates of
// IkSolver::wrist_point_levers: each distance at q is at least its value at q0 less its
// largest change since, with q - q0 modulo 2 pi per joint. It only ever says clear: near a
// family the distances are computed, so verdicts and families are singularity()'s own.
struct SingularityMemo {
  Vector6d q = Vector6d::Zero();
  SingularityDistances at;
  bool known = false;

  bool proves_clear(const Vector6d& now, double margin_deg, const std::array<double, kDof>& levers) const {
    if (!known) return false;
    constexpr double kDeg = 180.0 / M_PI;
    // The slack (1e-9 degrees) covers the rounding of singularity()'s own arithmetic.
    const double floor = margin_deg + 1e-9;
    const Vector6d step = turned(now, q);
    if (at.wrist_deg - step[4] * kDeg < floor || at.elbow_deg - step[2] * kDeg < floor) return false;
    double moved = 0.0;  // how far the wrist point can have moved, in metres
    for (int j = 0; j < kDof; ++j) moved += levers[size_t(j)] * step[j];
    return moved < at.shoulder_reach_m && at.shoulder_deg - kDeg * moved / (at.shoulder_reach_m - moved) >= floor;
  }
  void remember(const Vector6d& at_q, const SingularityDistances& d) {
    q = at_q;
    at = d;
    known = true;
  }
};

// What the free spin's search keeps per (spin, posture label), so that each is near the
// joint angles it is asked at next (the DP asks a state's neighbours one sample on, at the
// same spin and label): the collision witness and pair memo (CollisionData::Witness,
// PairMemo), the holding torques and the singularity distances.
struct SearchMemo {
  CollisionData::Witness witness;
  CollisionData::PairMemo pairs;
  TorqueMemo torques;
  SingularityMemo singularity;
};

class SampleChecker {
 public:
  SampleChecker(const EvaluationContext& ctx, const Pose& base, const EvaluationRequest& request)
      : ctx_(ctx), base_(base), request_(request), data_(ctx.robot), verdict_request_(request.collision) {
    if (request.check_collisions && ctx.scene && ctx.collision_model)
      collision_ = std::make_unique<CollisionData>(ctx.robot, *ctx.collision_model);
    verdict_request_.verdict_only = true;
    verdict_request_.report = Report::First;
    // |g| of the gravity gravity_torques uses, the world's turned into the base frame (a
    // base's rotation is checked to a tolerance, not exact, so its norm is taken as it is).
    torque_lipschitz_ = (base.linear().transpose() * world_gravity()).norm() * gravity_torque_lipschitz(ctx.robot);
  }

  // Rules 0, 3, 5 and 2 at q; the torque is written to tau.
  void check(const Vector6d& q, SampleVerdict& v, Vector6d& tau) {
    if (lazy_torques()) {
      // EvaluationRequest::verdicts_only: rules 0, 3 and 2, then the torque (KDL's RNE, the
      // costliest rule left) only where the sample is still feasible.
      poll_stop(request_.stop);
      check_limits(q, v);
      check_singularity(q, v);
      check_collision(q, v);
      if (v.rules) {
        tau.setConstant(std::numeric_limits<double>::quiet_NaN());
        return;
      }
      check_torque(q, v, tau);
      return;
    }
    check_cheap(q, v, tau);
    if (!request_.all_rules && v.rules) return;
    check_collision(q, v);
  }

  // Rules 0, 3 and 5 (microseconds; check() then asks rule 2, the collision query, the
  // costly one). Rule 5 is judged here on the static torques, unless the request's torque
  // model is dynamic: then finish() judges it on the path's dynamic torques.
  void check_cheap(const Vector6d& q, SampleVerdict& v, Vector6d& tau) {
    poll_stop(request_.stop);  // every checked sample of both evaluations passes here
    check_limits(q, v);
    check_singularity(q, v);
    check_torque(q, v, tau);
  }

  // Rule 0 on the tracked, unwrapped angles (limit_violation).
  void check_limits(const Vector6d& q, SampleVerdict& v) const {
    const int j = limit_violation(ctx_.robot, q);
    if (j < 0) return;
    v.rules |= kRuleLimit;
    v.limit_joint = std::int8_t(j);
  }

  // Rule 1's branch change from `prev` (flag_branch_change, at the request's margin).
  void flag_jump(const Vector6d& prev, SampleVerdict& v) const {
    flag_branch_change(may_be_cuspidal(ctx_.ik.family()), ctx_.ik, prev, request_.singularity_margin_deg, v);
  }

  // Rule 3: the nearest singular family closer than the margin, if any. Along a track the
  // checker's own SingularityMemo is near (one checker follows one posture at a time); the
  // reference path (tests) computes the distances at every sample.
  void check_singularity(const Vector6d& q, SampleVerdict& v) {
    v.family = nearest_singularity(q, request_.collision.reference ? nullptr : &singularity_);
    if (v.family >= 0) v.rules |= kRuleSingular;
  }

  // finish_track with this checker's workspace, base and torque model. With lazy torques
  // and no feasible sample, the torques left out are computed and the track finished
  // again: its figures are then over every tracked sample (finish_track).
  void finish(const std::vector<double>& times, PostureTrack& track, const std::vector<int>* pieces = nullptr) {
    finish_track(ctx_.robot, times, track, data_, base_, request_.torque_model, pieces, !request_.verdicts_only);
    if (!lazy_torques() || track.interval_begin >= 0) return;
    bool missing = false;
    for (size_t i = 0; i < track.q.size(); ++i)
      if (track.q[i].allFinite() && !track.tau[i].allFinite()) {
        check_torque(track.q[i], track.verdicts[i], track.tau[i]);
        missing = true;
      }
    if (missing)
      finish_track(ctx_.robot, times, track, data_, base_, request_.torque_model, pieces, !request_.verdicts_only);
  }

  // Rule 5 on the static torques (unless the torque model is dynamic: finish_track judges
  // it), which are written to tau.
  void check_torque(const Vector6d& q, SampleVerdict& v, Vector6d& tau) {
    tau = gravity_torques(ctx_.robot, data_, q, base_);
    if (request_.torque_model != TorqueModel::kStatic) return;
    int worst;
    if (torque_ratio(tau, worst) >= 1.0) {
      v.rules |= kRuleTorque;
      v.torque_joint = std::int8_t(worst);
    }
  }

  // Rules 3, 2 and 5 as a yes or no, for the free spin's search; rule 5 on the static
  // torques (see TorqueModel). Cheapest first: the singularity distances (closed form),
  // then the collision query, then the gravity torques (KDL's RNE), which most states of a
  // spin grid never reach because they collide. `memo`, when given, is used and kept
  // instead of the checker's own witness and pair memo, and proves singularities and
  // torques clear where it can (not on the reference path, which computes them at every
  // state).
  bool search_feasible(const Vector6d& q, SearchMemo* memo = nullptr) {
    poll_stop(request_.stop);
    const bool plain = request_.collision.reference;
    SingularityMemo* singularity = memo && !plain ? &memo->singularity : nullptr;
    TorqueMemo* torques = memo && !plain ? &memo->torques : nullptr;
    if (nearest_singularity(q, singularity) >= 0 || !collision_free(q, memo)) return false;
    if (torques && torques->proves_within_limits(q, torque_lipschitz_, ctx_.robot.torque_limits())) return true;
    const Vector6d tau = gravity_torques(ctx_.robot, data_, q, base_);
    if (torques) torques->remember(q, tau);
    int worst;
    return torque_ratio(tau, worst) < 1.0;
  }

  // Rule 2 as a yes or no (the free spin's search): the margin check's verdict-only mode,
  // whose pairs are not reported; with `memo`'s witness and pair memo swapped in.
  bool collision_free(const Vector6d& q, SearchMemo* memo = nullptr) {
    if (!collision_) return true;
    if (memo) {
      std::swap(collision_->witness, memo->witness);
      std::swap(collision_->memo, memo->pairs);
    }
    weldcpp::check(*ctx_.scene, ctx_.robot, *ctx_.collision_model, *collision_, q, base_, verdict_request_, result_);
    if (memo) {
      std::swap(collision_->witness, memo->witness);
      std::swap(collision_->memo, memo->pairs);
    }
    return result_.ok;
  }

  void check_collision(const Vector6d& q, SampleVerdict& v) {
    if (!collision_) return;
    weldcpp::check(*ctx_.scene, ctx_.robot, *ctx_.collision_model, *collision_, q, base_,
                   request_.verdicts_only ? verdict_request_ : request_.collision, result_);
    if (!result_.ok) {
      v.rules |= kRuleCollision;
      v.pair = result_.pairs.empty() ? result_.nearest : result_.pairs.front();
    }
  }

 private:
  // EvaluationRequest::verdicts_only's static torques where rules 1-3 hold only.
  bool lazy_torques() const { return request_.verdicts_only && request_.all_rules && !request_.whole_seam; }

  // Rule 3: the singularity family (0 shoulder, 1 elbow, 2 wrist, 3 the Jacobian of a
  // general arm) nearest to q among those
  // closer than the margin, or -1; -1 without computing the distances where `memo` proves
  // q clear of every family, else the memo keeps q's distances.
  std::int8_t nearest_singularity(const Vector6d& q, SingularityMemo* memo) const {
    if (memo && memo->proves_clear(q, request_.singularity_margin_deg, ctx_.ik.wrist_point_levers())) return -1;
    // A general arm's one family, proven clear by a Cholesky factorisation instead of the
    // SVD (IkSolver::proves_jacobian_clear); like the memo, only where shortcuts are on.
    if (memo && ctx_.ik.proves_jacobian_clear(q, request_.singularity_margin_deg)) return -1;
    const SingularityDistances s = ctx_.ik.singularity(q);
    if (memo) memo->remember(q, s);
    const double d[4] = {s.shoulder_deg, s.elbow_deg, s.wrist_deg, s.jacobian_deg};
    std::int8_t family = -1;
    for (int f = 0; f < 4; ++f)
      if (d[f] < request_.singularity_margin_deg && (family < 0 || d[f] < d[family])) family = std::int8_t(f);
    return family;
  }

  // Rule 5: the largest |tau_j| / limit_j, and its joint.
  double torque_ratio(const Vector6d& tau, int& worst) const {
    return tau.cwiseAbs().cwiseQuotient(ctx_.robot.torque_limits()).maxCoeff(&worst);
  }

  const EvaluationContext& ctx_;
  Pose base_;
  const EvaluationRequest& request_;
  RobotData data_;
  std::unique_ptr<CollisionData> collision_;
  CheckRequest verdict_request_;
  CheckResult result_;
  Matrix6d torque_lipschitz_;
  SingularityMemo singularity_;
};

// The tool poses in the base frame.
std::vector<Pose> in_base_frame(const std::vector<Pose>& poses, const Pose& base);

// The sample whose IK solutions are the postures: the first one, or, for a path that
// starts out of reach (a seam longer than the arm, spec/cases.md cases 1 and 2), the
// reachable sample nearest the base, from which postures are followed both ways.
size_t seed_sample(const std::vector<IkSolutions>& solutions, const std::vector<Pose>& local);

// Sizes and times: throws std::invalid_argument.
void check_path(const std::vector<Pose>& poses, const std::vector<double>& times);

}  // namespace weldcpp::evaluation_detail
