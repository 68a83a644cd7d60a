// FK of the bundled URDFs against the spec's DH tables (an independent product of
// standard-DH matrices, cpp/tests/dh_oracle.hpp).
#include <gtest/gtest.h>

#include <random>

#include "dh_oracle.hpp"
#include "weldcpp/model/dynamics.hpp"
#include "weldcpp/model/kinematics.hpp"

using namespace weldcpp;

class Kinematics : public ::testing::TestWithParam<std::string> {
 protected:
  Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + GetParam() + ".urdf");
};

TEST_P(Kinematics, ToolAndWristMatchDhProduct) {
  RobotData data(robot);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<Pose> links(robot.links().size());
  const int flange = robot.link_index("flange");
  ASSERT_GE(flange, 0);
  for (int k = 0; k < 1000; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    const Eigen::Matrix4d expected_tool = oracle::frame(GetParam(), q.data(), 6) * oracle::flange_to_weld_tip(GetParam());
    const Pose tool = fk(robot, data, q);
    EXPECT_LT((tool.matrix() - expected_tool).cwiseAbs().maxCoeff(), 1e-12);
    // The wrist: DH frames 4 and 6 (the flange) must sit where the DH product puts them.
    link_poses(robot, data, q, Pose::Identity(), links.data());
    const Eigen::Matrix4d f6 = oracle::frame(GetParam(), q.data(), 6);
    EXPECT_LT((links[flange].matrix() - f6).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Matrix4d f4 = oracle::frame(GetParam(), q.data(), 4);
    const Pose link5 = links[robot.link_index("link5")];  // link 5's frame = DH frame 4 turned by q5
    EXPECT_LT((link5.translation() - f4.topRightCorner<3, 1>()).norm(), 1e-12);
  }
}

TEST_P(Kinematics, JacobianMatchesFiniteDifferences) {
  RobotData data(robot);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 50; ++k) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    const Matrix6d J = jacobian(robot, data, q);
    const Pose T = fk(robot, data, q);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vector6d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Pose Tp = fk(robot, data, qp), Tm = fk(robot, data, qm);
      const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
      // Angular velocity from the skew part of dR R^T.
      const Eigen::Matrix3d W = (Tp.linear() - Tm.linear()) / (2 * h) * T.linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-7);
      EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-7);
    }
  }
}

TEST_P(Kinematics, LimitsFromUrdf) {
  const double rpm = 2 * M_PI / 60;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(robot.speed_limits()[i], (i < 3 ? 5 : 10) * rpm, 1e-12);
    EXPECT_DOUBLE_EQ(robot.torque_limits()[i], i < 3 ? 65.0 : 20.0);
  }
}

TEST_P(Kinematics, GravityIsLinearInBasePlacement) {
  // A base turned upside down feels the opposite gravity: the holding torques flip sign.
  RobotData data(robot);
  const Vector6d q = (Vector6d() << 0.3, -0.7, 1.1, 0.4, -0.9, 0.2).finished();
  Pose ceiling = Pose::Identity();
  ceiling.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Vector6d floor_tau = gravity_torques(robot, data, q, Pose::Identity());
  const Vector6d ceiling_tau = gravity_torques(robot, data, q, ceiling);
  EXPECT_LT((floor_tau + ceiling_tau).norm(), 1e-12);
  EXPECT_GT(floor_tau.norm(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(BundledRobots, Kinematics, ::testing::Values("puma_like", "ur_like"));
