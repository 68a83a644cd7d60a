#pragma once
// The feasibility engine (spec/welding.md "Feasibility of one posture along one seam"):
// every IK posture at the first sample, tracked by continuity along a sampled torch path,
// with a verdict at every sample: joint position limits (rule 0, spec/robots.md), reach (no
// jump), collision (margin), singularity (margin), joint speed and torque limits (static
// torques, or dynamic ones on request). One
// call per (robot, scene, base, path); no per-sample call crosses into Python.
#include <cstdint>
#include <vector>

#include "weldcpp/collision/collision.hpp"
#include "weldcpp/ik/ik.hpp"
#include "weldcpp/parallel.hpp"

namespace weldcpp {

// spec/welding.md rules 1-5 and spec/robots.md's rule 0, as bits of SampleVerdict::rules.
// Rule 0 came last, so it has the next bit (the others keep theirs); failures are named in
// rule order: limit, reach, collision, singular, speed, torque (first_failure).
enum Rule : std::uint8_t {
  kRuleReach = 1,      // no IK solution, or the tracked solution jumped (branch change)
  kRuleCollision = 2,  // a pair of bodies within the margin
  kRuleSingular = 4,   // within the singularity margin
  kRuleSpeed = 8,      // a joint speed at or above its limit
  kRuleTorque = 16,    // a torque at or above its limit (static by default, see TorqueModel)
  kRuleLimit = 32,     // rule 0: a tracked, unwrapped joint angle outside its position limits
                       // (Robot::position_lower/upper; no margin, spec/robots.md)
};

// kJacobian: a general arm's one family, the smallest singular value of its Jacobian
// (SingularityDistances::jacobian_deg).
enum SingularFamily : std::int8_t { kShoulder = 0, kElbow = 1, kWrist = 2, kJacobian = 3 };

// Why a sample failed: the rules, and for each the joint, family or pair concerned (the
// worst joint for speed and torque; for rule 0 the joint furthest outside its limits).
struct SampleVerdict {
  std::uint8_t rules = 0;
  std::int8_t speed_joint = -1, torque_joint = -1, family = -1, limit_joint = -1;
  // Rule 1 at a sample where the tracked solution jumped although the previous sample was
  // clear of every singular family (IkSolver::is_singular at the request's margin): a
  // cuspidal change of solution (spec/robots.md, the general IK's last paragraph). Never for
  // the two closed-form families, which are not cuspidal (evaluation_sample.hpp,
  // may_be_cuspidal): only arms of the general solver.
  bool cuspidal = false;
  CollisionPair pair;  // link -1 when no collision
  bool feasible() const { return rules == 0; }
};

// What the free-spin DP optimises (see evaluate_path_free_spin).
enum class SpinObjective : std::uint8_t {
  kLongestRun,        // the longest run keeping rules 0-5, then the least joint motion
  kLowestSpeedRatio,  // criterion 3: keeping rules 0, 1, 2, 3, 5, the lowest peak speed ratio
};

// Which torques rule 5 checks against the limits (issue 15). Both are always computed and
// reported; kStatic is the paper's rule (spec/robots.md: gravity only).
enum class TorqueModel : std::uint8_t {
  kStatic,   // the holding torques (gravity_torques)
  kDynamic,  // the inverse dynamics along the path (inverse_dynamics with the tracked
             // speeds and accelerations). The free spin's DP keeps the static rule in its
             // search (a sample's acceleration depends on its neighbours, not on a state);
             // the track it returns is judged on the dynamic torques.
};

struct EvaluationRequest {
  CheckRequest collision;                // margin 0.01 m, the base's mount (spec/robots.md)
  double singularity_margin_deg = 6.0;   // spec/robots.md
  // A tracked solution that moves more than this between two samples has changed branch
  // (or met a singularity). Sampling keeps real motion far below it: at 2 mm and 15 mm/s
  // per sample, the 5 rpm limit allows 4 degrees.
  double jump_tol_rad = 10.0 * M_PI / 180.0;
  // When false, a sample that already fails a cheaper rule skips the collision query (its
  // verdict then lists the rules found so far). True gives every rule that fails.
  bool all_rules = true;
  // Screening for a search (weldcpp.closest): only whether a posture keeps rules 0, 1, 2,
  // 3 and 5 on the whole path matters. Postures start at the first sample (none when it is
  // out of reach), the free spin's runs too, and a posture is checked up to its first
  // failure only: later samples are left unchecked (q NaN, rule reach). Speed is judged
  // as usual (a search rescales it: joint speeds scale with the travel speed).
  bool whole_seam = false;
  // Verdicts and the ranking's figures only (a placement sweep, weldcpp.placement): the
  // collision query stops at its first proof (CheckRequest::verdict_only: the pair it
  // reports may carry an upper bound of its distance, not FCL's exact one), and the
  // dynamic torques are not computed (tau_dyn empty, NaN rows in Python; their figures 0)
  // unless rule 5 judges them (TorqueModel::kDynamic). With all_rules, the static torques are computed only
  // where rules 0-3 hold (elsewhere tau is NaN and rule 5 unflagged): rule 5 comes last in
  // the order failures are named, and the figures are taken over feasible samples, unless
  // no sample is feasible, when every torque is computed after all. So feasibility,
  // intervals, speeds, the figures and each posture's first failure are as usual.
  bool verdicts_only = false;
  bool check_collisions = true;
  // Free torch spin (camera not kept): candidate spins about tool z at most this far apart,
  // and the largest spin change between two samples (spec/welding.md, issue 6).
  double spin_step_deg = 10.0;
  SpinObjective spin_objective = SpinObjective::kLongestRun;
  TorqueModel torque_model = TorqueModel::kStatic;
  // Threads for the postures of one fixed-spin evaluation (0: one per core). A study that
  // runs evaluations in parallel processes sets 1.
  unsigned threads = 0;
  // Set from another thread to stop the evaluation early (Ctrl-C in Python): it then
  // throws Interrupted. Null: runs to the end.
  StopFlag stop = nullptr;
};

// One posture followed along the path.
struct PostureTrack {
  PostureLabel start_label = 0;        // its IK label at the seed sample (see evaluate_path)
  std::vector<Vector6d> q;             // tracked joint angles, unwrapped (NaN where lost)
  std::vector<Vector6d> qd;            // joint speeds, rad/s (central differences)
  std::vector<Vector6d> tau;           // static holding torques, N·m
  std::vector<Vector6d> qdd;           // joint accelerations, rad/s^2 (joint_accelerations)
  std::vector<Vector6d> tau_dyn;       // dynamic torques, N·m (inverse_dynamics at q, qd, qdd);
                                       // empty where not computed (verdicts_only, static model)
  std::vector<double> spin;            // free spin: the turn about tool z applied to each given pose (rad)
  std::vector<SampleVerdict> verdicts;
  // Summary (spec/welding.md "Figures"), over the longest contiguous feasible interval
  // [interval_begin, interval_end] (sample indices; begin = -1 when no sample is feasible;
  // then over every tracked sample). Percentages of the limits.
  double feasible_fraction = 0;
  int interval_begin = -1, interval_end = -1;
  double qd_mean_pct = 0, tau_mean_pct = 0, qd_max_pct = 0, tau_max_pct = 0;
  int qd_max_joint = -1, tau_max_joint = -1;
  // The dynamic torques over the same samples, and the largest |tau_dyn - tau| over joints
  // and samples: in N·m, and in % of the joint's limit (each its own maximum; the joint is
  // that of the % one).
  double tau_dyn_mean_pct = 0, tau_dyn_max_pct = 0, tau_diff_max_nm = 0, tau_diff_max_pct = 0;
  int tau_dyn_max_joint = -1, tau_diff_max_joint = -1;
  bool feasible() const { return feasible_fraction == 1.0; }
};

// The environment of an evaluation; scene and model may be null (no collision check).
struct EvaluationContext {
  const Robot& robot;
  const IkSolver& ik;
  const Scene* scene = nullptr;
  const RobotCollisionModel* collision_model = nullptr;
};

// Evaluates every posture along the path: `poses` are world poses of the robot's tool
// frame, `times` their times (s, increasing), the base placed at `base`. The postures are
// the IK solutions at the first sample; when it is out of reach, at the reachable sample
// nearest the base, followed from there both ways. A solution's joint outside its position
// limits at that sample starts from its value +- 2 pi where that is within them
// (start_within_limits). Throws std::invalid_argument for
// mismatched sizes, non-increasing or non-finite times, a pose that is not a rigid motion
// or a request value out of range (weldcpp/io/validate.hpp), before any work starts.
std::vector<PostureTrack> evaluate_path(const EvaluationContext& ctx, const std::vector<Pose>& poses,
                                        const std::vector<double>& times, const Pose& base,
                                        const EvaluationRequest& request);

// Free spin: the spin about tool z is chosen per sample (candidates every
// request.spin_step_deg plus the exact front and behind spins, turning by at most one step
// between samples) by dynamic programming over (sample, spin, tracked solution): per
// starting posture (the IK label where its run starts), the longest run of samples that
// are all feasible, then, by request.spin_objective, the least total joint motion (rules
// 0-5, speed included) or the lowest peak joint speed ratio (rules 0, 1, 2, 3, 5;
// criterion 3); outside that run the posture is followed with the run's end spins. For a
// general arm in a scene, the candidates where the tool body is within the margin of the
// scene (tool_body_offends) are left out of the postures' labels and unsolved until a track
// needs them (docs/feasibility.md "The free spin of a general arm").
std::vector<PostureTrack> evaluate_path_free_spin(const EvaluationContext& ctx, const std::vector<Pose>& poses,
                                                  const std::vector<double>& times, const Pose& base,
                                                  const EvaluationRequest& request);

// Fills a track's speeds, accelerations, dynamic torques (with `data`, for the base placed at
// `base`), per-sample speed verdicts (and, with TorqueModel::kDynamic, torque verdicts) and
// summary from its q, tau and verdicts (shared by both evaluations). `pieces`, when given,
// numbers each sample's piece of the track (the free spin: before its run, the run, after
// it): speeds are not differenced across two pieces, and the feasible interval lies within
// one piece.
// `dynamic_torques` false skips the inverse dynamics (EvaluationRequest::verdicts_only).
void finish_track(const Robot& robot, const std::vector<double>& times, PostureTrack& track, RobotData& data,
                  const Pose& base, TorqueModel torque_model = TorqueModel::kStatic,
                  const std::vector<int>* pieces = nullptr, bool dynamic_torques = true);

}  // namespace weldcpp
