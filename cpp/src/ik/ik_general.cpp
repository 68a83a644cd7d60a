// The general 6R solver (ik_general.hpp): the method chosen from the axis pattern, and the
// polish, check and merge that every candidate root goes through.
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "ik/ik_common.hpp"
#include "ik/ik_general.hpp"

namespace weldcpp::ik_general {
namespace {
constexpr double kAxisTol = 1e-9;  // a / L or sin(alpha) below this: the axes meet / are parallel
// spec/robots.md: every solution within 1e-9 m and 1e-9 rad; duplicates within 1e-6 rad.
constexpr double kPoseTol = 1e-9;
constexpr double kDuplicate = 1e-6;
// A solution whose scaled Jacobian's smallest singular value is below this is flagged
// singular (about 1e-3 rad from a singularity of the wrist kind).
constexpr double kSingularFlag = 1e-3;
// Below this smallest singular value of J_s (about 1.6 degrees of the equivalent angle,
// SingularityDistances::jacobian_deg) a solution's close partner is looked for; the 2D
// search's grid is coarser than the 1D search's samples, and it looks further (4 degrees).
constexpr double kNearSingular = 0.02, kNearSingular2d = 0.05;
}  // namespace

GeneralIk::GeneralIk(const DhModel& dh, double length)
    : rows_(rows_of(dh)),
      frame6_to_tool_(dh.frame6_to_tool),
      tool_to_frame6_(dh.frame6_to_tool.inverse()),
      length_(length > 0 ? length : 1.0) {
  const Rows& r = rows_;
  auto problem = [&](int first) {
    Position3RProblem pb;
    pb.r1 = r[size_t(first)];
    pb.r2 = r[size_t(first + 1)];
    pb.r3 = r[size_t(first + 2)];
    pb.scale = length_;
    return pb;
  };
  std::ostringstream why;
  const bool wrist_meets = std::abs(r[4].a) < kAxisTol * length_ && std::abs(r[4].sa) > kAxisTol;
  const bool forearm_meets = std::abs(r[3].a) < kAxisTol * length_ && std::abs(r[3].sa) > kAxisTol;
  position_ = problem(0);
  const bool shoulder_simple = position_.linear();
  position_.least_squares = shoulder_simple;  // the 1D searches (Position3R::clamped)
  if (wrist_meets && shoulder_simple) {
    method_ = Method::kSearchWrist;
    why << "axes 5 and 6 intersect (a5 = 0) and axis 1 meets or is parallel to axis 2: 1D search over joint 4, "
           "joints 1-3 by the position subproblem of the point where axes 5 and 6 meet";
  } else if (forearm_meets && shoulder_simple) {
    method_ = Method::kSearchJoint6;
    why << "axes 4 and 5 intersect (a4 = 0) and axis 1 meets or is parallel to axis 2: 1D search over joint 6, "
           "joints 1-3 by the position subproblem of the point where axes 4 and 5 meet";
  } else {
    const char* pattern = shoulder_simple ? "neither axes 5, 6 nor axes 4, 5 intersect"
                                          : "axis 1 neither meets nor is parallel to axis 2";
    method_ = Method::kPolynomial;  // accept() reads it during the probes
    prepare_polynomial(false);
    bool works = polynomial_works();
    if (!works) {
      // The elimination degenerates on some special geometries (axis 1 meeting axis 2, for
      // one) but not on the same arm read from the tool to the base.
      prepare_polynomial(true);
      works = polynomial_works();
    }
    if (works) {
      why << pattern << ": the 16th-degree polynomial of Raghavan and Roth (joint "
          << (poly_.reversed ? "4, of the chain reversed from tool to base" : "3") << "), from one 24 x 24 eigenproblem";
    } else {
      method_ = Method::kSearch2d;
      why << pattern << ", and the Raghavan-Roth elimination degenerates on this arm either way (special geometry)"
          << ": 2D search over joints 5 and 6, joints 1-3 by the position subproblem of axis 4's foot";
    }
  }
  why_ = why.str();
  for (int k = 0; k < kSamples1d; ++k) {
    sample_x_[size_t(k)] = -M_PI + 2 * M_PI * k / kSamples1d;
    sample_c_[size_t(k)] = std::cos(sample_x_[size_t(k)]);
    sample_s_[size_t(k)] = std::sin(sample_x_[size_t(k)]);
  }
}

bool GeneralIk::polynomial_works() const {
  // Three fixed, unremarkable joint vectors: an arm whose elimination degenerates there
  // (dependent columns of Q, a singular leading matrix) has a special geometry, and is tried
  // reversed, else gets the 2D search. Poses where it degenerates on an arm that passes fall
  // back to the 2D search one by one.
  const Thetas probes[3] = {{0.3, -0.7, 1.1, 0.4, -0.9, 0.2}, {-1.2, 0.5, -0.3, 2.1, 0.8, -1.6},
                            {2.4, 1.3, 0.6, -1.9, 2.2, 0.9}};
  for (const Thetas& t : probes) {
    GeneralSolutions out;
    const Pose T06 = chain_pose(rows_, Pose::Identity(), t);
    if (!polynomial(T06 * frame6_to_tool_, T06, out)) return false;
    bool found = false;  // the probe's own joint vector among the solutions
    for (int k = 0; k < out.count && !found; ++k) found = within_wrapped(out.t[size_t(k)], t, kDuplicate);
    if (!found) return false;
  }
  return true;
}

const char* GeneralIk::method_name() const {
  switch (method_) {
    case Method::kSearchWrist:
      return "search_1d_joint4";
    case Method::kSearchJoint6:
      return "search_1d_joint6";
    case Method::kPolynomial:
      return "polynomial_raghavan_roth";
    default:
      return "search_2d_joints56";
  }
}

void GeneralIk::solve(const Pose& target, GeneralSolutions& out) const {
  out.count = 0;
  const Pose T06 = target * tool_to_frame6_;
  if (method_ == Method::kPolynomial) {
    if (!polynomial(target, T06, out)) search_2d(target, T06, out);
  } else if (method_ == Method::kSearch2d) {
    search_2d(target, T06, out);
  } else {
    search_1d(target, T06, out);
  }
  // Near a singularity two solutions come close together (a double root in the limit), and
  // a search's bracket or grid cell may hold both, giving one seed. They lie apart along the
  // Jacobian's null direction: from each near-singular solution, seeds a little way along
  // it either side find its partner.
  const int found = out.count;
  for (int k = 0; k < found; ++k) {
    if (!out.near_singular[size_t(k)]) continue;
    // The seeds below look 0.05-0.2 rad along the null direction. Where another solution
    // already lies within 0.05 rad on every joint, nearer than the first seed, the pair that
    // merges here was found by the search, and the seeds would return to one of the two
    // (issue 25, speed). Not further: on a GoFa-like pose three roots lay in a row, 0.02 and
    // 0.2 rad apart, and a 0.3 rad reach skipped the search that finds the middle one.
    // 5,000 poses each of the CRX, wrist_offset and GoFa-like arms give the same solution
    // sets with and without this.
    bool has_partner = false;
    for (int j = 0; j < found && !has_partner; ++j)
      has_partner = j != k && within_wrapped(out.t[size_t(j)], out.t[size_t(k)], 0.05);
    if (has_partner) continue;
    const Vector6d v = out.null_direction[size_t(k)];
    for (double step : {0.05, 0.2})
      for (int sign = -1; sign <= 1; sign += 2) {
        Thetas t = out.t[size_t(k)];
        for (int i = 0; i < kDof; ++i) t[size_t(i)] += sign * step * v[i];
        accept(target, t, 30, out);
      }
  }
}

void GeneralIk::accept(const Pose& target, Thetas t, int iterations, GeneralSolutions& out) const {
  for (double& x : t)
    if (!std::isfinite(x)) return;
  auto known = [&](const Thetas& x) {
    for (int k = 0; k < out.count; ++k)
      if (within_wrapped(out.t[size_t(k)], x, kDuplicate)) return true;
    return false;
  };
  if (known(t)) return;
  const PolishResult p =
      polish(rows_, frame6_to_tool_, target, t, iterations, kPoseTol, out.t.data(), out.count, kDuplicate);
  if (!p.converged) return;
  for (double& x : t) x = ik_detail::wrap_angle(x);
  if (known(t)) return;
  if (out.count == kMaxSolutions) return;  // cannot happen for a 6R arm (at most 16)
  out.t[size_t(out.count)] = t;
  Matrix6d J_s = p.flange_jacobian;
  J_s.topRows<3>() /= length_;
  // Most solutions are far from singular: a Cholesky factorisation proves it at a fraction
  // of the SVD's cost (ik_newton.cpp); the SVD runs only for the near-singular ones.
  const double near_threshold = method_ == Method::kSearch2d ? kNearSingular2d : kNearSingular;
  const bool near = !ik_general::smallest_singular_value_above(J_s, near_threshold);
  out.near_singular[size_t(out.count)] = near;
  out.singular[size_t(out.count)] = false;
  if (near) {
    // The smallest singular value and its right singular vector, as the smallest eigenpair
    // of J_s^T J_s: cheaper than the 6 x 6 Jacobi SVD (issue 25, speed), and as accurate
    // where it matters (the squared value's rounding, 1e-16 of the largest, is far
    // below kSingularFlag^2 = 1e-6).
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(J_s.transpose() * J_s);
    out.singular[size_t(out.count)] = std::sqrt(std::max(eig.eigenvalues()[0], 0.0)) < kSingularFlag;
    out.null_direction[size_t(out.count)] = eig.eigenvectors().col(0);
  }
  ++out.count;
}

double GeneralIk::smallest_singular_value_at(const Thetas& t) const {
  return smallest_singular_value(scaled_jacobian(rows_, t, length_));
}

bool GeneralIk::smallest_singular_value_above(const Thetas& t, double sigma) const {
  return ik_general::smallest_singular_value_above(scaled_jacobian(rows_, t, length_), sigma);
}

}  // namespace weldcpp::ik_general
