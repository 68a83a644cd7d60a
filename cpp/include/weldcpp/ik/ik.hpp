#pragma once
// Inverse kinematics of any 6R arm (spec/robots.md), every posture, in a fixed-capacity
// result (design.md: no heap allocation per call), and the distances to the singular
// families: closed forms for the two families of the paper (spherical wrist, three parallel
// axes), a general solver (ik_general.hpp: a 1D or 2D search, Newton-polished) otherwise.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "weldcpp/model/dh.hpp"

namespace weldcpp {

namespace ik_general {
class GeneralIk;
}

enum class IkFamily {
  SphericalWrist,  // PUMA-like: axes 4, 5, 6 meet at the wrist centre (Pieper)
  ParallelAxes,    // UR-like: axes 2, 3, 4 parallel
  General,         // any other 6R arm: the general solver (a wrist offset, a random arm)
};

// A 6R arm has at most 16 IK solutions (Raghavan and Roth); the closed forms give 8.
constexpr int kMaxIkSolutions = 16;

// A posture label. Closed forms: bit 0 shoulder, bit 1 elbow, bit 2 wrist; a set bit is the
// "-" branch. Shoulder: the sign of the square root that places the wrist in front of or
// behind axis 1; elbow: the sign of the elbow angle's sine; wrist: the sign of sin(theta_5).
// General arms (spec/robots.md): the solution's index in the canonical order of the pose's
// solutions (joint vectors sorted lexicographically), a name at one pose only; along a path
// a posture is followed by continuity.
using PostureLabel = std::uint8_t;
std::string posture_name(PostureLabel label);  // closed forms, e.g. "S+E-W+"

struct IkSolution {
  Vector6d q = Vector6d::Zero();  // joint angles, wrapped to (-pi, pi]
  PostureLabel label = 0;
  bool singular = false;  // a degenerate pose: some of the 8 branches coincide here
};

// Up to 16 solutions, no heap allocation.
struct IkSolutions {
  std::array<IkSolution, kMaxIkSolutions> solutions;
  int count = 0;
  const IkSolution& operator[](int i) const { return solutions[i]; }
};

// Distances to the singular families, in degrees (0 on the family, at most 90).
//  wrist:    theta_5 to the nearest multiple of pi (axes 4 and 6 aligned);
//  elbow:    the elbow angle to 0 or pi (the arm stretched or folded; for the spherical
//            wrist the angle between the upper arm and the elbow-to-wrist-centre line);
//  shoulder: no joint angle of its own (spec/robots.md). Its 6-degree equivalent is the
//            angle, seen from the shoulder (DH frame 0 origin raised by d_1 on axis 1),
//            between axis 1 and the wrist point (the wrist centre; for three parallel
//            axes the point where axes 5 and 6 meet), measured in the arm's plane:
//            atan2(|rho|, |h|), rho the wrist point's distance from the plane of axis 1
//            and axis 2's normal, h its height above the shoulder. rho = 0 is exactly
//            where the shoulder's two IK branches meet and the Jacobian loses rank.
//  jacobian (general arms only, spec/robots.md): the scaled geometric Jacobian at the flange,
//            J_s = [J_v / L_arm; J_w], has smallest singular value sigma; its distance is
//            acos(1 - sigma^2), the angle between axes 4 and 6 of a pure spherical-wrist
//            singularity of the same sigma (the matrix [z4 z5 z6] with z4.z6 = cos(theta) has
//            sigma = sqrt(1 - cos(theta))). So the 6-degree margin is sigma < 0.0740.
//            The closed forms leave it at 90 and keep their three families.
struct SingularityDistances {
  double shoulder_deg = 90, elbow_deg = 90, wrist_deg = 90, jacobian_deg = 90;
  // |(rho, h)|, in metres: how far the wrist point is from the shoulder in the arm's plane
  // (what bounds how fast shoulder_deg can change nearby: IkSolver::wrist_point_levers).
  double shoulder_reach_m = 0;
  double min() const { return std::min(std::min(shoulder_deg, jacobian_deg), std::min(elbow_deg, wrist_deg)); }
};

class IkSolver {
 public:
  // Reads the DH parameters from the robot's axes and picks the family: a closed form
  // where one applies, else the general solver, whose method follows the axis pattern.
  explicit IkSolver(const Robot& robot);

  IkFamily family() const { return family_; }
  const DhModel& dh() const { return dh_; }
  // The method solve() uses ("closed_form_spherical_wrist", "closed_form_parallel_axes",
  // "search_1d_joint4", "search_1d_joint6", "polynomial_raghavan_roth", "search_2d_joints56")
  // and why it was chosen.
  std::string method() const;
  std::string method_reason() const;
  // How many solutions solve() can return: 8 for the closed forms, 16 otherwise.
  int max_solutions() const { return family_ == IkFamily::General ? kMaxIkSolutions : 8; }
  // A label's name: "S+E-W+" for the closed forms, "P3" (canonical index) otherwise.
  std::string posture_name(PostureLabel label) const;

  // All solutions for the pose of the tool frame in the base frame. An unreachable pose
  // gives count = 0. At a wrist singularity the solutions form a continuum; one is returned
  // per branch and flagged singular: for the spherical wrist joint 4 keeps 0 and joint 6
  // takes the whole rotation about the aligned axes; for three parallel axes (axes 4 and 6
  // aligned) joint 6 puts o_4 at the planar arm's mid reach (ik_parallel_axes.cpp).
  // Never NaN. A pose with NaN or inf, or whose rotation part is not a rotation within
  // kRotationTolerance (validate.hpp), is std::invalid_argument "tool_in_base: ...":
  // issue 16, 1.5 * R gave four "solutions" whose FK is far from the pose.
  void solve(const Pose& tool_in_base, IkSolutions& out) const;
  // The general solver on any arm, the closed-form ones included (tests compare the two).
  // Solutions in canonical order, labelled by their index; `singular` flags a solution
  // within about 1e-3 rad of a singularity (smallest singular value of J_s below 1e-3).
  void solve_general(const Pose& tool_in_base, IkSolutions& out) const;

  // std::invalid_argument "q[i]: expected a finite number" for NaN or inf (issue 16: NaN
  // gave min() = nan, so is_singular was false); margin_deg in [0, 90].
  SingularityDistances singularity(const Vector6d& q) const;
  bool is_singular(const Vector6d& q, double margin_deg = 6.0) const;
  // A general arm only: true when q is proven at least margin_deg from its Jacobian family
  // (singularity(q).jacobian_deg >= margin_deg) without the SVD that computes the distance:
  // jacobian_deg >= margin <=> sigma_min >= sqrt(1 - cos(margin)), and sigma_min above a
  // value is a Cholesky factorisation of J_s^T J_s - value^2 I (issue 26: the SVD was a
  // third of a general arm's free-spin evaluation). False means "not proven" (always for
  // the closed-form families, whose distances are cheap, and for a non-finite q).
  bool proves_jacobian_clear(const Vector6d& q, double margin_deg) const;

  // How fast the singularity distances can change (issue 11: a configuration near one whose
  // distances are known is proven clear of every family without computing its own). In
  // radians of distance per radian of joint motion: wrist_deg moves with joint 5 alone and
  // elbow_deg with joint 3 alone, at rate 1 at most (distances of an angle to a multiple
  // of pi). shoulder_deg is the angle of w = (rho, h), which joint 1 does not change (it
  // turns the arm's plane with the wrist point in it); turning joint j >= 2 moves the wrist
  // point by at most |dq_j| times its lever D_j, a bound of the point's distance from axis
  // j at every configuration (the sum of |(a_r, d_r)| over the DH rows from j to the wrist
  // point), so the angle of w turns by at most sum_j D_j |dq_j| / (|w| - that sum).
  // wrist_point_levers()[j] is D_j (0 for joints 1 and 6).
  const std::array<double, kDof>& wrist_point_levers() const { return wrist_point_levers_; }

 private:
  void solve_spherical_wrist(const Pose& T06, IkSolutions& out) const;
  void solve_parallel_axes(const Pose& T06, IkSolutions& out) const;
  void add(IkSolutions& out, const double (&theta)[6], PostureLabel label, bool singular) const;
  void solve_general_t06(const Pose& tool_in_frame0, IkSolutions& out) const;

  DhModel dh_;
  IkFamily family_;
  std::string closed_form_reason_;
  // The general solver, built for every arm (solve_general); shared: IkSolver stays copyable.
  std::shared_ptr<const ik_general::GeneralIk> general_;
  double length_ = 1.0;  // L_arm, for the scaled Jacobian
  // Constant pieces of the DH chain, precomputed for the hot path.
  Pose frame0_from_base_, tool_to_frame6_, m6_inverse_, m1_inverse_, m5_inverse_, undo_row4_;
  Eigen::Matrix3d rx_minus_alpha6_;
  // For singularity(): cos and sin of each row's alpha, and the spherical wrist's elbow
  // angle offset (the free spin asks the distances of every state it checks).
  std::array<double, kDof> cos_alpha_{}, sin_alpha_{};
  double elbow_phi_ = 0.0;
  std::array<double, kDof> wrist_point_levers_{};
};

}  // namespace weldcpp
