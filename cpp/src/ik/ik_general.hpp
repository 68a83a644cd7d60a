#pragma once
// The general 6R IK (spec/robots.md "Every 6R arm: the general IK"): shared pieces of the
// search methods (ik_search_1d.cpp, ik_search_2d.cpp), the position subproblem of three
// revolute joints (ik_position_3r.cpp) and the Newton polish of every root (ik_newton.cpp).
// Everything works on DH angles theta (theta_i = q_i + offset_i) in DH frame 0, with
// fixed-size storage only (design.md: no heap allocation per call).
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "weldcpp/model/dh.hpp"

#include "ik_common.hpp"  // beside this file (the unit tests include it by a relative path)

namespace weldcpp::ik_general {

// A DH row with its alpha's cosine and sine.
struct Row {
  double d = 0, a = 0, ca = 1, sa = 0;
};
using Rows = std::array<Row, kDof>;
Rows rows_of(const DhModel& dh);

// A_i(theta) = Rz(theta) Tz(d) Tx(a) Rx(alpha).
Pose row_transform(const Row& r, double theta);

// Joint angles as DH thetas, a candidate solution.
using Thetas = std::array<double, kDof>;

// Whether every joint of a and b differs by less than tol, modulo a turn: the test for a
// duplicate solution or seed (stops at the first joint that differs). Inline: the polish
// asks it after every step.
inline bool within_wrapped(const Thetas& a, const Thetas& b, double tol) {
  for (int i = 0; i < kDof; ++i)
    if (!(std::abs(ik_detail::wrap_angle(a[size_t(i)] - b[size_t(i)])) < tol)) return false;
  return true;
}

// ---- The position subproblem of three revolute joints -------------------------------
// Find (t1, t2, t3) with A1(t1) A2(t2) A3(t3) w = P: a point w fixed after the third row
// placed at P given before the first. The conditions |P|^2 and P_z (both free of t1) give
// one trigonometric equation in t3 of degree 2 (Pieper's quartic), of degree 1 when the
// first row has a = 0 (its axis meets the next) or sin(alpha) = 0 (parallel to it).
struct Position3R {
  // cos and sin of t1, t2, t3 (the searches need the rotations, the angles only at a root).
  double c[3], s[3];
  double angle(int i) const { return std::atan2(s[i], c[i]); }
  // Degree-1 cases only: bit 0 the sign of the arc-cosine giving t3, bit 1 the sign of the
  // square root giving t2 (or t1's partner): a label each solution keeps while the target
  // moves continuously, which the 1D search needs to follow each branch.
  int branch;
  // The branch is at a fold (the two signs of a root coincide here, within rounding).
  bool fold;
  // Degree-1 cases: the point is out of the subproblem's reach here, and this is its
  // least-squares solution (the arc-cosine's or the square root's argument clamped, as
  // IK-Geo's subproblems do). The 1D search's residual is then continuous through the
  // edges of the reachable windows, which on near-singular poses can be narrower than the
  // samples; a root found there is only a seed for the polish.
  bool clamped;
  // How far out of reach when clamped: the arc-cosine's argument beyond 1, or the square
  // root's argument below 0 over scale^2 (0 when not clamped).
  double excess;
};
struct Position3RProblem {
  Row r1, r2, r3;
  double scale = 1.0;  // a length of the chain, for tolerances
  // Degree-1 cases: return least-squares solutions where the point is out of reach
  // (Position3R::clamped) instead of none.
  bool least_squares = false;
  // The first row's a or sin(alpha) is zero (a degree-1 equation, labelled branches).
  bool linear() const;
};
// Up to 4 solutions in `out`; returns how many. `only` (0..3, degree-1 cases) computes the
// solution of that branch label alone, when it exists: the 1D search's refinement follows
// one branch, and the other three cost as much again (issue 25, speed). Elsewhere ignored.
int solve_position_3r(const Position3RProblem& pb, const Eigen::Vector3d& w, const Eigen::Vector3d& P,
                      Position3R (&out)[4], int only = -1);

// ---- Newton polish -------------------------------------------------------------------
// The tool pose of the DH chain (frame 0 -> tool) at thetas.
Pose chain_pose(const Rows& rows, const Pose& frame6_to_tool, const Thetas& t);
// Damped Gauss-Newton on the pose error of the tool frame: position error in metres and
// the rotation error's angle in radians. Returns true when both are within `tol` after at
// most `max_iterations` steps.
struct PolishResult {
  double position_error = 0, rotation_error = 0;
  Matrix6d flange_jacobian;  // the geometric Jacobian at the flange at the final thetas (frame 0)
  int iterations = 0;
  bool converged = false;
  // Stopped early: a step landed within `duplicate` rad of one of the `known` solutions.
  bool duplicate = false;
};
// With `known` (n_known solutions, already polished): stops as soon as a step lands within
// `duplicate` rad of one of them (wrapped, every joint), since the iteration then converges
// to that root, which the caller would drop as a duplicate (issue 25, speed: most of the
// near-singular partner seeds return to the solution they started from). Newton's basins
// of two roots split about half-way between them, so this loses a root only when two lie
// within about 2 x `duplicate` of each other.
PolishResult polish(const Rows& rows, const Pose& frame6_to_tool, const Pose& target, Thetas& t,
                    int max_iterations, double tol, const Thetas* known = nullptr, int n_known = 0,
                    double duplicate = 0);
// The geometric Jacobian at the flange (frame 6 origin), in frame 0, with its linear rows
// divided by `length` (dimensionless): its smallest singular value measures nearness to a
// singularity (IkSolver::singularity for general arms).
Matrix6d scaled_jacobian(const Rows& rows, const Thetas& t, double length);
double smallest_singular_value(const Matrix6d& J);
bool smallest_singular_value_above(const Matrix6d& J, double sigma);

}  // namespace weldcpp::ik_general

namespace weldcpp::ik_general {

// How the general solver searches (spec/robots.md, after IK-Geo's decomposition by axis
// pattern): a 1D search over one joint where a pair of axes at one end of the chain meets,
// else a 2D search.
enum class Method : std::uint8_t {
  // Axes 5 and 6 intersect (a_5 = 0): for each theta_4 the point where they meet is a
  // position subproblem of joints 1-3; the residual is the angle between axes 5 and 6.
  // CRX, HC10, the paper's wrist_offset arm (and both closed-form families).
  kSearchWrist,
  // Axes 4 and 5 intersect (a_4 = 0): the point where they meet is fixed in frame 5, so
  // for each theta_6 it is known and is a position subproblem of joints 1-3; the residual
  // is the angle between axes 4 and 5. GoFa (its a_5 offset keeps axes 5 and 6 apart).
  // (Searching joint 3 from the shoulder's intersection instead was tried: on GoFa that
  // subproblem is reachable in windows narrower than the samples.)
  kSearchJoint6,
  // Anything else: the elimination of Raghavan and Roth, every solution from one 24 x 24
  // eigenproblem (ik_polynomial.cpp), of the chain or of the chain reversed; a random 6R arm.
  kPolynomial,
  // Where that elimination degenerates (special geometry; checked on probe poses when the
  // solver is built, and per pose): a grid over (theta_5, theta_6); for each, joints 1-3 place axis 4's
  // foot by the position subproblem, the residual is axis 4's direction; every grid point
  // near a root seeds the Newton polish.
  kSearch2d,
};

constexpr int kMaxSolutions = 16;  // a 6R arm has at most 16 (Raghavan and Roth)

struct GeneralSolutions {
  std::array<Thetas, kMaxSolutions> t;
  std::array<bool, kMaxSolutions> singular{};
  // Whether each may have a close partner: its scaled Jacobian's smallest singular value is
  // below the method's threshold (GeneralIk::solve looks for the partner).
  std::array<bool, kMaxSolutions> near_singular{};
  // For the near-singular ones: the scaled Jacobian's right singular vector of its smallest
  // singular value (the direction to the partner), from the one SVD that also sets
  // `singular` (issue 25, speed: it was computed twice).
  std::array<Vector6d, kMaxSolutions> null_direction;
  int count = 0;
};

class GeneralIk {
 public:
  // `length` is the arm's length scale (L_arm) for tolerances and the scaled Jacobian.
  GeneralIk(const DhModel& dh, double length);
  Method method() const { return method_; }
  const char* method_name() const;
  // Why this method: the axis pattern found.
  const std::string& why() const { return why_; }
  // Every solution of the tool pose `target` (tool frame in DH frame 0), in DH thetas.
  void solve(const Pose& target, GeneralSolutions& out) const;
  const Rows& rows() const { return rows_; }
  // Smallest singular value of the scaled Jacobian at thetas (singularity()).
  double smallest_singular_value_at(const Thetas& t) const;
  // Whether that smallest singular value is above `sigma`: J_s^T J_s - sigma^2 I is positive
  // definite (its Cholesky factorisation succeeds). A fraction of the SVD's cost; the
  // evaluation asks it of every state it checks, and most are far from singular.
  bool smallest_singular_value_above(const Thetas& t, double sigma) const;

  // Search resolution (samples of the searched joint over a turn; grid points per axis).
  static constexpr int kSamples1d = 64;
  static constexpr int kGrid2d = 48;

 private:
  void search_1d(const Pose& target, const Pose& T06, GeneralSolutions& out) const;
  void search_2d(const Pose& target, const Pose& T06, GeneralSolutions& out) const;
  // Method::kPolynomial: false (and nothing added) where the elimination degenerates.
  bool polynomial(const Pose& target, const Pose& T06, GeneralSolutions& out) const;
  // Sets poly_ for the chain as given, or reversed (the tool as the base; see
  // ik_polynomial.cpp).
  void prepare_polynomial(bool reversed);
  bool polynomial_works() const;
  // Polishes a candidate and keeps it when it reaches the pose and is new. A candidate that
  // is already a solution (within 1e-6 rad) is dropped before its polish (two labels meet
  // at a fold of the subproblem, and so does their root).
  void accept(const Pose& target, Thetas t, int iterations, GeneralSolutions& out) const;

  Rows rows_;
  Pose frame6_to_tool_, tool_to_frame6_;
  double length_;
  Method method_;
  std::string why_;
  Position3RProblem position_;  // rows 1-3
  // The polynomial method's arm-only matrices (ik_polynomial.cpp).
  struct Polynomial {
    // The rows it eliminates: the arm's, or those of the reversed chain, whose joint j is
    // -theta_(7-j) and whose pose is prefix_inverse T06^-1.
    Rows rows;
    bool reversed = false;
    Pose prefix_inverse = Pose::Identity();
    Eigen::Matrix<double, 14, 27> left;  // P: the 14 quantities' coefficients of the 27 products
    // The quadratic's coefficients in x3 before the elimination, in the monomials of x4, x5.
    Eigen::Matrix<double, 14, 9> a, b, c;
    Eigen::Matrix<double, 9, 1> constant_monomials;  // the constant product's half-angle form
    Eigen::Matrix<double, 9, 9> right_interpolation;  // the 3 x 3 nodes' products, inverted
    Pose inverse_a1[3], inverse_a2[3];                  // A1^-1, A2^-1 at the nodes
  } poly_;
  // The 1D search's samples of the searched joint, and their cos and sin.
  std::array<double, kSamples1d> sample_x_, sample_c_, sample_s_;
};

}  // namespace weldcpp::ik_general
