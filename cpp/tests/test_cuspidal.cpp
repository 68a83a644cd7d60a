// Cuspidal changes (spec/robots.md, the general IK's last paragraph): a branch change (rule
// reach) is cuspidal when the arm may be cuspidal and the previous tracked sample is clear of
// every singular family. The closed-form families may not be (evaluation_sample.hpp). The
// singular configurations are by hand: the wrist family is theta_5 within the margin of 0.
#include <gtest/gtest.h>

#include "weldcpp/evaluation/evaluation.hpp"
#include "weldcpp/model/kinematics.hpp"
#include "../src/evaluation/evaluation_sample.hpp"

using namespace weldcpp;
using namespace weldcpp::evaluation_detail;

namespace {
const std::string kUrdf = std::string(WELDCPP_URDF_DIR) + "/ur_like.urdf";
}

TEST(Cuspidal, TheClosedFormFamiliesAreNotCuspidal) {
  EXPECT_FALSE(may_be_cuspidal(IkFamily::SphericalWrist));
  EXPECT_FALSE(may_be_cuspidal(IkFamily::ParallelAxes));
}

TEST(Cuspidal, ABranchChangeIsCuspidalOnlyAwayFromTheSingularFamilies) {
  const Robot robot = Robot::from_urdf_file(kUrdf);
  const IkSolver ik(robot);
  const Vector6d clear = (Vector6d() << 0.3, -1.2, 1.4, -0.6, 1.0, 0.4).finished();
  Vector6d wrist = clear;
  wrist[4] = 5.9 * M_PI / 180;  // 5.9 deg from theta_5 = 0: within the 6 deg margin
  ASSERT_GT(ik.singularity(clear).min(), 6.0);
  for (const bool arm : {true, false}) {
    SampleVerdict v;
    flag_branch_change(arm, ik, clear, 6.0, v);
    EXPECT_EQ(v.rules, kRuleReach);
    EXPECT_EQ(v.cuspidal, arm);  // an arm that may be cuspidal, clear of every family
    SampleVerdict w;
    flag_branch_change(arm, ik, wrist, 6.0, w);
    EXPECT_EQ(w.rules, kRuleReach);
    EXPECT_FALSE(w.cuspidal);  // near the wrist family: a singular branch change
    SampleVerdict x;
    flag_branch_change(arm, ik, wrist, 5.8, x);  // the margin decides
    EXPECT_EQ(x.cuspidal, arm);
  }
}

TEST(Cuspidal, AFakedJumpOfTheUrLikeIsABranchChange) {
  // A joint line at 0.2 deg per sample with a jump tolerance of 0.1 deg: every step after the
  // first sample is a jump, far from the singular families, and not cuspidal (closed form).
  const Robot robot = Robot::from_urdf_file(kUrdf);
  const IkSolver ik(robot);
  RobotData data(robot);
  const Vector6d q0 = (Vector6d() << 0.3, -1.2, 1.4, -0.6, 1.0, 0.4).finished();
  std::vector<Pose> poses;
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) {
    poses.push_back(fk(robot, data, q0 + Vector6d::Constant(0.2 * M_PI / 180 * i)));
    times.push_back(0.5 * i);
  }
  EvaluationRequest request;
  request.jump_tol_rad = 0.1 * M_PI / 180;
  const auto tracks = evaluate_path(EvaluationContext{robot, ik}, poses, times, Pose::Identity(), request);
  const PostureTrack* mine = nullptr;
  for (const auto& t : tracks)
    if ((t.q[0] - q0).cwiseAbs().maxCoeff() < 1e-9) mine = &t;
  ASSERT_NE(mine, nullptr);
  for (size_t i = 1; i < poses.size(); ++i) {
    EXPECT_EQ(mine->verdicts[i].rules, kRuleReach) << i;
    EXPECT_FALSE(mine->verdicts[i].cuspidal) << i;
  }
}
