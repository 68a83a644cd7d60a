// Python binding of a numeric multi-start IK on KDL, as Robot.ik_numeric: the peer of the
// general IK in benchmarks/bench_ik_general.py and an oracle in the tests (issue 25), done
// as a MoveIt user would do it: KDL's ChainIkSolverPos_LMA from many seeds. It is not the
// product's IK (Robot.ik is); it lives in the bindings only, and uses no weldcpp solver.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "arrays.hpp"
#include "released.hpp"
#include "robot_handle.hpp"

namespace weldcpp::bindings {

namespace {

// spec/robots.md "Every 6R arm": a solution reaches the pose within 1e-9 m and 1e-9 rad;
// two solutions closer than 1e-6 rad (every joint, wrapped) are one.
constexpr double kPoseTolerance = 1e-9;
constexpr double kMergeTolerance = 1e-6;
// LMA stops when its weighted error norm is below eps (L = identity here: metres and
// radians weigh alike), or when its joint increments fall under eps_joints.
constexpr double kLmaEps = 1e-12;
constexpr double kLmaEpsJoints = 1e-15;
// KDL measures a rotation error with Rotation::GetRot, which returns exactly zero below
// KDL::epsilon (1e-6; Vector::Norm does the same): LMA alone ends ~1e-7 from the pose.
// Up to this many Gauss-Newton steps on the exact error (below) finish the job.
constexpr int kPolishSteps = 4;

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2 * M_PI : a;
}

KDL::Frame to_kdl(const Pose& X) {
  KDL::Frame f;
  for (int i = 0; i < 3; ++i) {
    f.p(i) = X.translation()(i);
    for (int j = 0; j < 3; ++j) f.M(i, j) = X.linear()(i, j);
  }
  return f;
}

// goal - reached as (position, rotation vector of R_goal R^T), both in the base frame,
// computed without KDL's epsilon cut-offs.
Vector6d pose_error(const KDL::Frame& reached, const KDL::Frame& goal) {
  Eigen::Matrix3d R, G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = reached.M(i, j), G(i, j) = goal.M(i, j);
  const Eigen::AngleAxisd aa(G * R.transpose());
  Vector6d e;
  for (int i = 0; i < 3; ++i) e[i] = goal.p(i) - reached.p(i);
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

std::vector<Vector6d> numeric_ik(const KDL::Chain& chain, const KDL::Frame& goal, const Array& seeds,
                                 py::ssize_t n, int max_iterations, StopFlag stop) {
  Eigen::Matrix<double, 6, 1> L = Eigen::Matrix<double, 6, 1>::Ones();
  KDL::ChainIkSolverPos_LMA lma(chain, L, kLmaEps, max_iterations, kLmaEpsJoints);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);  // reference point: the tool, base-frame axes
  KDL::JntArray q0(kDof), q(kDof);
  KDL::Jacobian J(kDof);
  KDL::Frame reached;
  std::vector<Vector6d> out;
  for (py::ssize_t i = 0; i < n; ++i) {
    if ((i & 63) == 0) poll_stop(stop);
    for (int j = 0; j < kDof; ++j) q0(j) = seeds.data()[i * kDof + j];
    lma.CartToJnt(q0, goal, q);  // its return code is not trusted: the FK check below is
    Vector6d e = Vector6d::Constant(1.0);
    for (int step = 0; step <= kPolishSteps; ++step) {
      if (fk.JntToCart(q, reached) < 0) break;
      e = pose_error(reached, goal);
      if (step == kPolishSteps || e.norm() > 1e-3 || e.norm() < 1e-14) break;  // not near a solution, or done
      if (jac_solver.JntToJac(q, J) < 0) break;
      const Matrix6d Jm = J.data;
      q.data += Jm.transpose() * (Jm * Jm.transpose() + 1e-12 * Matrix6d::Identity()).ldlt().solve(e);
    }
    if (!(e.head<3>().norm() <= kPoseTolerance && e.tail<3>().norm() <= kPoseTolerance)) continue;
    Vector6d s;
    for (int j = 0; j < kDof; ++j) s[j] = wrap(q(j));
    bool seen = false;
    for (const Vector6d& t : out) {
      double d = 0;
      for (int j = 0; j < kDof; ++j) d = std::max(d, std::abs(wrap(s[j] - t[j])));
      if (d < kMergeTolerance) {
        seen = true;
        break;
      }
    }
    if (!seen) out.push_back(s);
  }
  return out;
}

}  // namespace

void bind_numeric_ik(py::module_& m) {
  auto robot = py::reinterpret_borrow<py::class_<RobotHandle>>(m.attr("Robot"));
  robot.def(
      "ik_numeric",
      [](RobotHandle& r, const ArrayLike& pose, const ArrayLike& seeds_in, int max_iterations) {
        const KDL::Frame goal = to_kdl(to_pose(pose, "pose"));
        const Array seeds = as_array(seeds_in, "seeds");
        if (seeds.ndim() != 2 || seeds.shape(1) != kDof)
          throw py::value_error("seeds: expected shape (S, 6), got " + shape_of(seeds));
        const py::ssize_t n = seeds.shape(0);
        check_rows(seeds, n, "seeds");
        if (max_iterations < 1)
          throw py::value_error("max_iterations: expected a positive count, got " + std::to_string(max_iterations));
        const std::shared_ptr<Robot> model = r.model;  // kept alive while the GIL is released
        std::vector<Vector6d> res;
        // ~20-100 us a seed: thousands of seeds are a long call, Ctrl-C polled.
        run_released([&](StopFlag stop) { res = numeric_ik(model->chain(), goal, seeds, n, max_iterations, stop); },
                     n >= 256);
        py::array_t<double> q({py::ssize_t(res.size()), py::ssize_t(kDof)});
        for (size_t k = 0; k < res.size(); ++k)
          for (int j = 0; j < kDof; ++j) q.mutable_at(py::ssize_t(k), j) = res[k][j];
        return q;
      },
      py::arg("pose"), py::arg("seeds"), py::arg("max_iterations") = 500, R"doc(
Numeric multi-start IK on KDL: a benchmark peer and test oracle, not the product's IK.

KDL's ``ChainIkSolverPos_LMA`` (Levenberg-Marquardt, task-space weights all 1, so metres
and radians weigh alike) on the robot's KDL chain, from each seed in turn, as a MoveIt
user would run a numeric solver from random seeds. KDL zeroes rotation errors below
``KDL::epsilon`` (1e-6), so each result within 1e-3 of the pose gets up to 4 Gauss-Newton
steps (KDL's Jacobian, an exact rotation error). Only results that KDL's forward kinematics
then puts within 1e-9 m and 1e-9 rad of the pose are kept; they are wrapped to (-pi, pi]
and merged when every joint is within 1e-6 rad. Use ``ik`` for the closed-form
or general solver, which returns every solution.

Parameters
----------
pose : array_like, shape (4, 4)
    The pose of the tool frame in the base frame (as for ``ik``).
seeds : array_like, shape (S, 6)
    Start configurations, one LMA run each.
max_iterations : int, default 500
    LMA's iteration limit per seed (KDL's default).

Returns
-------
ndarray, shape (k, 6)
    The distinct solutions, in the order first found; k = 0 when no seed converged.
)doc");
}

}  // namespace weldcpp::bindings
