// The feasibility engine from C++ alone (a controller's use): a joint-space line mapped to
// tool poses is tracked back exactly, torques are the statics', and a box in the way is
// found.
#include <gtest/gtest.h>

#include <random>

#include "weldcpp/model/dynamics.hpp"
#include "weldcpp/evaluation/evaluation.hpp"
#include "../src/evaluation/evaluation_sample.hpp"

using namespace weldcpp;

namespace {
const std::string kUrdf = std::string(WELDCPP_URDF_DIR) + "/ur_like.urdf";
}

TEST(Evaluation, TracksAJointLineAndItsTorques) {
  const Robot robot = Robot::from_urdf_file(kUrdf);
  const IkSolver ik(robot);
  RobotData data(robot);
  const Vector6d q0 = (Vector6d() << 0.1, -1.2, 1.3, -0.5, 1.0, 0.2).finished();
  const Vector6d q1 = (Vector6d() << 0.5, -0.9, 1.1, -0.3, 1.3, 0.6).finished();
  std::vector<Pose> poses;
  std::vector<double> times;
  std::vector<Vector6d> line;
  for (int i = 0; i <= 100; ++i) {
    line.push_back(q0 + (q1 - q0) * (i / 100.0));
    poses.push_back(fk(robot, data, line.back()));
    times.push_back(i * 0.5);
  }
  const EvaluationContext ctx{robot, ik, nullptr, nullptr};
  const auto tracks = evaluate_path(ctx, poses, times, Pose::Identity(), EvaluationRequest{});
  ASSERT_GE(tracks.size(), 1u);
  const PostureTrack* mine = nullptr;
  for (const auto& t : tracks)
    if ((t.q[0] - q0).cwiseAbs().maxCoeff() < 1e-9) mine = &t;
  ASSERT_NE(mine, nullptr);
  for (size_t i = 0; i < line.size(); ++i) {
    EXPECT_LT((mine->q[i] - line[i]).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((mine->tau[i] - gravity_torques(robot, data, line[i], Pose::Identity())).norm(), 1e-12);
  }
  // The line moves every joint at a constant rate: the central differences give it back.
  EXPECT_LT((mine->qd[50] - (q1 - q0) / 50.0).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Evaluation, DynamicTorquesAlongAJointParabola) {
  // issue 15: a joint-space parabola has one acceleration, which the central second
  // differences give back exactly; the dynamic torques are inverse_dynamics there; and the
  // torque model decides which torques rule 5 judges.
  const Robot robot = Robot::from_urdf_file(kUrdf);
  const IkSolver ik(robot);
  RobotData data(robot);
  const Vector6d q0 = (Vector6d() << 0.1, -1.2, 1.3, -0.5, 1.0, 0.2).finished();
  const Vector6d dq = (Vector6d() << 0.4, 0.3, -0.2, 0.2, 0.3, 0.4).finished();
  const double T = 0.1;  // a fast move from rest: 0.3 rad in 0.1 s, 60 rad/s^2 on joint 2
  std::vector<Pose> poses;
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    poses.push_back(fk(robot, data, q0 + dq * s * s));
    times.push_back(s * T);
  }
  const Vector6d acc = 2 * dq / (T * T);
  const EvaluationContext ctx{robot, ik, nullptr, nullptr};
  for (const TorqueModel model : {TorqueModel::kStatic, TorqueModel::kDynamic}) {
    EvaluationRequest request;
    request.torque_model = model;
    const auto tracks = evaluate_path(ctx, poses, times, Pose::Identity(), request);
    const PostureTrack* mine = nullptr;
    for (const auto& t : tracks)
      if ((t.q[0] - q0).cwiseAbs().maxCoeff() < 1e-9) mine = &t;
    ASSERT_NE(mine, nullptr);
    double worst_static = 0, worst_dynamic = 0, interval_dynamic = 0;
    for (size_t i = 0; i < poses.size(); ++i) {
      EXPECT_LT((mine->qdd[i] - acc).cwiseAbs().maxCoeff(), 1e-6) << i;
      EXPECT_LT((mine->tau_dyn[i] - inverse_dynamics(robot, data, mine->q[i], mine->qd[i], mine->qdd[i],
                                                     Pose::Identity())).norm(), 1e-12);
      const double rs = mine->tau[i].cwiseAbs().cwiseQuotient(robot.torque_limits()).maxCoeff();
      const double rd = mine->tau_dyn[i].cwiseAbs().cwiseQuotient(robot.torque_limits()).maxCoeff();
      worst_static = std::max(worst_static, rs);
      worst_dynamic = std::max(worst_dynamic, rd);
      // The figures are over the longest feasible interval, or every sample when none is.
      const bool in = mine->interval_begin < 0 || (int(i) >= mine->interval_begin && int(i) <= mine->interval_end);
      if (in) interval_dynamic = std::max(interval_dynamic, rd);
      const bool fails = mine->verdicts[i].rules & kRuleTorque;
      EXPECT_EQ(fails, (model == TorqueModel::kStatic ? rs : rd) >= 1.0) << i;
    }
    EXPECT_GT(mine->tau_diff_max_nm, 0.1);
    EXPECT_NEAR(mine->tau_dyn_max_pct, 100 * interval_dynamic, 1e-9);
    // The move is fast enough that only the dynamic torques break a limit.
    EXPECT_LT(worst_static, 1.0);
    EXPECT_GE(worst_dynamic, 1.0);
  }
}

TEST(Evaluation, FindsABoxInTheWay) {
  const Robot robot = Robot::from_urdf_file(kUrdf);
  const IkSolver ik(robot);
  RobotData data(robot);
  const RobotCollisionModel model(robot);
  Scene scene;
  const Vector6d q = (Vector6d() << 0.1, -1.2, 1.3, -0.5, 1.0, 0.2).finished();
  const Pose tool = fk(robot, data, q);
  Pose box = Pose::Identity();
  box.translation() = tool.translation();  // a box around the tool point
  scene.add_box("box", Eigen::Vector3d(0.05, 0.05, 0.05), box, /*workpiece=*/false);
  const std::vector<Pose> poses{tool, tool};
  const std::vector<double> times{0.0, 1.0};
  const EvaluationContext ctx{robot, ik, &scene, &model};
  const auto tracks = evaluate_path(ctx, poses, times, Pose::Identity(), EvaluationRequest{});
  ASSERT_FALSE(tracks.empty());
  for (const auto& t : tracks) {
    EXPECT_TRUE(t.verdicts[0].rules & kRuleCollision);
    EXPECT_GE(t.verdicts[0].pair.object, 0);
  }
}

TEST(Evaluation, NearestSolutionEqualsUnwrappingEverySolutionWhole) {
  // nearest_solution leaves a solution at its first joint as far as the nearest so far; the
  // oracle unwraps every solution whole (unwrap_near) and takes the first of the nearest.
  // Bit for bit: index, unwrapped angles and distance, with ties (repeated solutions) and
  // references several turns away.
  using namespace weldcpp::evaluation_detail;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), turns(-3.0, 3.0);
  std::uniform_int_distribution<int> count(0, 8);
  int several = 0;  // trials where solutions compete
  for (int trial = 0; trial < 20000; ++trial) {
    IkSolutions s;
    s.count = count(rng);
    for (int k = 0; k < s.count; ++k)
      for (int j = 0; j < kDof; ++j) s.solutions[size_t(k)].q[j] = angle(rng);
    if (s.count > 2 && trial % 3 == 0) s.solutions[2] = s.solutions[0];  // a tie
    Vector6d ref;
    for (int j = 0; j < kDof; ++j) ref[j] = angle(rng) + 2 * M_PI * std::round(turns(rng));
    int want = -1;
    double want_d = std::numeric_limits<double>::infinity();
    Vector6d want_q = Vector6d::Zero();
    for (int k = 0; k < s.count; ++k) {
      const Vector6d u = unwrap_near(s[k].q, ref);
      const double d = (u - ref).cwiseAbs().maxCoeff();
      if (d < want_d) {
        want_d = d;
        want = k;
        want_q = u;
      }
    }
    Vector6d q = Vector6d::Zero();
    double d = 0.0;
    ASSERT_EQ(nearest_solution(s, ref, q, d), want) << "trial " << trial;
    ASSERT_EQ(d, want_d) << "trial " << trial;
    if (want >= 0) {
      ASSERT_TRUE((q.array() == want_q.array()).all()) << "trial " << trial;
      several += s.count > 1;
    }
  }
  EXPECT_GT(several, 10000);
}

TEST(Evaluation, SingularityDistancesChangeNoFasterThanTheirRates) {
  // IkSolver::wrist_point_levers against singularity() itself, on both bundled robots: from
  // random configurations, steps near and far (some wrapped by whole turns), no distance
  // falls by more than its rate allows; and SingularityMemo says clear only where no
  // family is within the margin (6 and 20 degrees), while near its reference it says so
  // for most configurations that are clear.
  using namespace weldcpp::evaluation_detail;
  constexpr double kDeg = 180.0 / M_PI;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (const char* name : {"ur_like", "puma_like"}) {
    const Robot robot = Robot::from_urdf_file(std::string(WELDCPP_URDF_DIR) + "/" + name + ".urdf");
    const IkSolver ik(robot);
    const auto& levers = ik.wrist_point_levers();
    EXPECT_EQ(levers[0], 0.0);
    EXPECT_EQ(levers[5], 0.0);
    EXPECT_GT(levers[1], 0.1);
    int bounded = 0, clear = 0, proven = 0, singular = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      Vector6d q0, dq;
      const double scale = trial % 2 ? 0.03 : 0.6;
      for (int j = 0; j < kDof; ++j) q0[j] = angle(rng), dq[j] = scale * angle(rng) / M_PI;
      dq[trial % kDof] += 2 * M_PI * ((trial / kDof) % 3 - 1);
      const Vector6d q = q0 + dq;
      const SingularityDistances a = ik.singularity(q0), b = ik.singularity(q);
      double moved = 0.0;
      for (int j = 0; j < kDof; ++j) moved += levers[size_t(j)] * std::abs(std::remainder(dq[j], 2 * M_PI));
      ASSERT_GE(b.wrist_deg, a.wrist_deg - std::abs(std::remainder(dq[4], 2 * M_PI)) * kDeg - 1e-9) << name;
      ASSERT_GE(b.elbow_deg, a.elbow_deg - std::abs(std::remainder(dq[2], 2 * M_PI)) * kDeg - 1e-9) << name;
      if (moved < a.shoulder_reach_m) {
        ASSERT_GE(b.shoulder_deg, a.shoulder_deg - kDeg * moved / (a.shoulder_reach_m - moved) - 1e-9)
            << name << " trial " << trial;
        ++bounded;
      }
      const double margin = trial % 3 ? 6.0 : 20.0;
      SingularityMemo memo;
      EXPECT_FALSE(memo.proves_clear(q, margin, levers));  // nothing known yet
      memo.remember(q0, a);
      const bool is_clear = b.min() >= margin;
      if (memo.proves_clear(q, margin, levers)) {
        ASSERT_TRUE(is_clear) << name << " trial " << trial;
        proven += scale < 0.1;
      }
      clear += is_clear && scale < 0.1;
      singular += !is_clear;
    }
    EXPECT_GT(bounded, 5000) << name;
    EXPECT_GT(singular, 1000) << name;
    EXPECT_GT(proven, clear / 2) << name << ": " << proven << " of " << clear;
  }
}
