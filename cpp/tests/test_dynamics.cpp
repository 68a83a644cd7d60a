// Inverse dynamics (issue 15) from C++: its static limit is the statics, joint 1 turning
// alone about a vertical axis needs no torque, and the path accelerations (central second
// differences) converge at second order. The comparison with an independent solver
// (Pinocchio's rnea) and the closed-form centripetal load are in tests/test_dynamics.py.
// And the holding torques' Lipschitz bound (issue 11) against KDL's torques, with the free
// spin's TorqueMemo built on it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "weldcpp/model/dynamics.hpp"
#include "../src/evaluation/evaluation_sample.hpp"

using namespace weldcpp;

namespace {

Pose placed(double roll, double pitch, double yaw, const Eigen::Vector3d& xyz) {
  // spec/robots.md: R = Rz(yaw) Ry(pitch) Rx(roll).
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  p.translation() = xyz;
  return p;
}

// Floor, wall, ceiling and a skewed base.
std::vector<Pose> bases() {
  return {placed(0, 0, M_PI, {0.5, -0.3, 0}), placed(0, M_PI / 2, 0, {0, 0, 0.8}),
          placed(M_PI, 0, 0.3, {0.1, 0.2, 2.0}), placed(0.2, 1.1, -0.7, {0.3, 0, 0.5})};
}

Vector6d random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector6d v;
  for (int i = 0; i < kDof; ++i) v[i] = u(rng);
  return v;
}

}  // namespace

class Dynamics : public ::testing::TestWithParam<std::string> {
 protected:
  Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + GetParam() + ".urdf");
};

TEST_P(Dynamics, AtRestEqualsTheStatics) {
  RobotData data(robot);
  std::mt19937 rng(3);
  for (const Pose& base : bases())
    for (int k = 0; k < 200; ++k) {
      const Vector6d q = random_vector(rng, M_PI);
      const Vector6d tau = inverse_dynamics(robot, data, q, Vector6d::Zero(), Vector6d::Zero(), base);
      EXPECT_LT((tau - gravity_torques(robot, data, q, base)).cwiseAbs().maxCoeff(), 1e-12);
    }
}

TEST_P(Dynamics, MotionAddsTorqueQuadraticInSpeed) {
  // tau(q, s qd, s^2 qdd) - tau(q, 0, 0) = s^2 (M(q) qdd + C(q, qd) qd): the path's speed
  // scales the dynamic part by its square (what the study's v_max figure relies on).
  RobotData data(robot);
  std::mt19937 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Vector6d q = random_vector(rng, M_PI), qd = random_vector(rng, 1.0), qdd = random_vector(rng, 2.0);
    const Vector6d g = gravity_torques(robot, data, q, Pose::Identity());
    const Vector6d one = inverse_dynamics(robot, data, q, qd, qdd, Pose::Identity()) - g;
    const Vector6d three = inverse_dynamics(robot, data, q, 3 * qd, 9 * qdd, Pose::Identity()) - g;
    EXPECT_LT((three - 9 * one).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(one.norm(), 1e-3);  // the inertias are there
  }
}

TEST_P(Dynamics, Joint1AloneAboutAVerticalAxisNeedsNoTorque) {
  // Joint 1 at constant speed, the others held: the arm's angular momentum about the vertical
  // axis is constant and gravity is along it, so joint 1 carries nothing.
  RobotData data(robot);
  std::mt19937 rng(9);
  const Pose floor = Pose::Identity(), ceiling = placed(M_PI, 0, 0, {0, 0, 2.5});
  for (const Pose& base : {floor, ceiling})
    for (int k = 0; k < 100; ++k) {
      const Vector6d q = random_vector(rng, M_PI);
      const Vector6d qd = (Vector6d() << 0.5236, 0, 0, 0, 0, 0).finished();
      EXPECT_NEAR(inverse_dynamics(robot, data, q, qd, Vector6d::Zero(), base)[0], 0.0, 1e-12);
      EXPECT_NEAR(gravity_torques(robot, data, q, base)[0], 0.0, 1e-12);
    }
}

TEST_P(Dynamics, BadInputThrows) {
  RobotData data(robot);
  Vector6d bad = Vector6d::Zero();
  bad[2] = std::nan("");
  EXPECT_THROW(inverse_dynamics(robot, data, Vector6d::Zero(), bad, Vector6d::Zero(), Pose::Identity()),
               std::invalid_argument);
  EXPECT_THROW(inverse_dynamics(robot, data, Vector6d::Zero(), Vector6d::Zero(), bad, Pose::Identity()),
               std::invalid_argument);
}

TEST_P(Dynamics, HoldingTorquesObeyTheirLipschitzBound) {
  // gravity_torque_lipschitz against KDL's own holding torques: for pairs of random
  // configurations, near and far apart, under four gravity directions, every joint's torque
  // changes by no more than the bound. And the bound is not vacuous: on small steps the
  // change reaches a fair share of it (a bound off by orders of magnitude would prove
  // nothing in the free spin's search).
  RobotData data(robot);
  const Matrix6d L = gravity_torque_lipschitz(robot);
  ASSERT_TRUE(L.allFinite());
  EXPECT_GT(L.minCoeff(), -1e-15);
  std::mt19937 rng(11);
  double tightest = 0.0;
  int checked = 0;
  for (const Pose& base : bases())
    for (const double scale : {1e-3, 0.05, 0.5, M_PI})
      for (int k = 0; k < 300; ++k) {
        const Vector6d q = random_vector(rng, M_PI), dq = random_vector(rng, scale);
        const Vector6d change = (gravity_torques(robot, data, q + dq, base) - gravity_torques(robot, data, q, base));
        const Vector6d bound = world_gravity().norm() * (L * dq.cwiseAbs());
        for (int i = 0; i < kDof; ++i) {
          ASSERT_LE(std::abs(change[i]), bound[i] + 1e-9) << "joint " << i + 1 << " q " << q.transpose()
                                                          << " dq " << dq.transpose();
          if (scale <= 0.05 && bound[i] > 1e-9) tightest = std::max(tightest, std::abs(change[i]) / bound[i]);
          ++checked;
        }
      }
  EXPECT_EQ(checked, 4 * 4 * 300 * kDof);
  EXPECT_GT(tightest, 0.25);
}

TEST_P(Dynamics, TorqueMemoSaysWithinLimitsOnlyWhereRneDoes) {
  // The free spin's TorqueMemo: where it proves a configuration within the torque limits
  // from the torques at another one, KDL's RNE agrees; and near its reference (joint steps up
  // to 0.02 rad, some wrapped by 2 pi: the torques are periodic) it proves most of them, so
  // that the search rarely runs RNE. The limits are lowered to 60 % so that a good share of
  // the configurations exceeds them.
  RobotData data(robot);
  const Matrix6d lipschitz = world_gravity().norm() * gravity_torque_lipschitz(robot);
  const Vector6d limits = 0.6 * robot.torque_limits();
  std::mt19937 rng(5);
  int proven = 0, within = 0, beyond = 0;
  for (const Pose& base : bases())
    for (int k = 0; k < 500; ++k) {
      const Vector6d q0 = random_vector(rng, M_PI);
      Vector6d q = q0 + random_vector(rng, k % 2 ? 0.02 : 0.5);
      q[k % kDof] += 2 * M_PI * ((k / kDof) % 3 - 1);
      const Vector6d tau = gravity_torques(robot, data, q, base);
      const bool ok = (tau.cwiseAbs().array() < limits.array()).all();
      within += ok;
      beyond += !ok;
      evaluation_detail::TorqueMemo memo;
      EXPECT_FALSE(memo.proves_within_limits(q, lipschitz, limits));  // nothing known yet
      memo.remember(q0, gravity_torques(robot, data, q0, base));
      if (memo.proves_within_limits(q, lipschitz, limits)) {
        ASSERT_TRUE(ok) << "q0 " << q0.transpose() << " q " << q.transpose();
        ++proven;
      }
    }
  EXPECT_GT(beyond, 200);
  EXPECT_GT(proven, within / 3);
}

INSTANTIATE_TEST_SUITE_P(BundledRobots, Dynamics, ::testing::Values("puma_like", "ur_like"));

namespace {
// A smooth joint motion and its exact acceleration.
Vector6d motion(double t) {
  Vector6d q;
  for (int j = 0; j < kDof; ++j) q[j] = std::sin((j + 1) * 0.7 * t + j) + 0.1 * j * t * t * t;
  return q;
}
Vector6d exact_acceleration(double t) {
  Vector6d a;
  for (int j = 0; j < kDof; ++j) {
    const double w = (j + 1) * 0.7;
    a[j] = -w * w * std::sin(w * t + j) + 0.6 * j * t;
  }
  return a;
}
// Largest acceleration error over the samples at times in [from, to], sampled every h on [0, 2].
double error(double h, double from, double to) {
  std::vector<Vector6d> q;
  std::vector<double> t;
  const int n = int(std::lround(2.0 / h));
  for (int i = 0; i <= n; ++i) {
    t.push_back(i * h);
    q.push_back(motion(t.back()));
  }
  std::vector<Vector6d> qdd;
  joint_accelerations(q, t, qdd);
  double worst = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from - 1e-12 && t[i] <= to + 1e-12)
      worst = std::max(worst, (qdd[i] - exact_acceleration(t[i])).cwiseAbs().maxCoeff());
  return worst;
}
}  // namespace

TEST(JointAccelerations, CentralDifferencesConvergeAtSecondOrder) {
  // Inside the path: halving the step divides the error by 4.
  const double h = 0.02;
  const double e1 = error(h, 0.2, 1.8), e2 = error(h / 2, 0.2, 1.8), e3 = error(h / 4, 0.2, 1.8);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2);
  EXPECT_NEAR(e2 / e3, 4.0, 0.2);
  EXPECT_LT(e2, 1e-2);  // h^2 / 12 max|q''''|
  // At the ends, the one-sided difference still converges (first order).
  const double end1 = error(h, 0.0, 0.0), end2 = error(h / 2, 0.0, 0.0);
  EXPECT_GT(end1 / end2, 1.8);
}

TEST(JointAccelerations, RunsOfTrackedSamples) {
  // A quadratic is differentiated exactly, on uneven times too; untracked samples stay NaN
  // and split the runs; a run of one or two samples has no measurable acceleration.
  const Vector6d a = (Vector6d() << 1, -2, 0.5, 3, 0, -1).finished();
  const std::vector<double> t{0.0, 0.1, 0.25, 0.3, 0.5, 0.6, 0.9, 1.0, 1.2};
  std::vector<Vector6d> q;
  for (double ti : t) q.push_back(0.5 * a * ti * ti + Vector6d::Constant(0.2) * ti);
  const Vector6d nan = Vector6d::Constant(std::nan(""));
  q[5] = nan;  // runs: 0-4, 6-8
  std::vector<Vector6d> qdd;
  joint_accelerations(q, t, qdd);
  for (size_t i : {0u, 1u, 2u, 3u, 4u, 6u, 7u, 8u}) EXPECT_LT((qdd[i] - a).cwiseAbs().maxCoeff(), 1e-9) << i;
  EXPECT_FALSE(qdd[5].allFinite());
  q[7] = nan;  // runs: 0-4, 6, 8
  joint_accelerations(q, t, qdd);
  EXPECT_EQ(qdd[6], Vector6d::Zero());
  EXPECT_EQ(qdd[8], Vector6d::Zero());
  EXPECT_THROW(joint_accelerations(q, std::vector<double>(3, 0.0), qdd), std::invalid_argument);
}
