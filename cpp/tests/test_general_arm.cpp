// A general arm (spec/robots.md "Every 6R arm") in the controller's seam check: the paper's
// third morphology, urdf/wrist_offset.urdf, read from files by SeamChecker, tracked along a
// straight seam by the same engine as the closed-form arms (the C++ API alone, no Python).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "weldcpp/model/kinematics.hpp"
#include "weldcpp/evaluation/seam_check.hpp"

using namespace weldcpp;

TEST(GeneralArm, SeamCheckerTracksEveryPostureOfTheWristOffsetArm) {
  char dir[] = "/tmp/weldcpp_generalXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string folder = dir;
  std::ofstream(folder + "/scene.json")
      << R"({"format": "weldcpp-scene/1", "robot": {"base": {"xyz_m": [0, 0, 0]}}, "objects": []})";
  const SeamChecker checker(std::string(WELDCPP_URDF_DIR) + "/wrist_offset.urdf", folder + "/scene.json");
  ASSERT_EQ(checker.ik().family(), IkFamily::General);

  // 60 mm along a line from FK(q0), orientation kept, 2 mm a sample at 15 mm/s.
  RobotData data(checker.robot());
  const Vector6d q0 = (Vector6d() << 0.3, -0.9, 1.2, 0.5, -1.1, 0.2).finished();
  const Pose X0 = fk(checker.robot(), data, q0);
  SeamPath path;
  const Eigen::Vector3d d = Eigen::Vector3d(0, 1, 0.3).normalized();
  for (int i = 0; i <= 30; ++i) {
    Pose X = X0;
    X.translation() += 0.002 * i * d;
    path.poses.push_back(X);
    path.times.push_back(0.002 * i / 0.015);
  }
  const auto tracks = checker.check(path);
  IkSolutions first;
  checker.ik().solve(X0, first);
  ASSERT_EQ(int(tracks.size()), first.count);
  int followed = 0;
  for (const PostureTrack& t : tracks) {
    // Each posture starts at its IK solution of the first pose, named by its canonical index.
    const IkSolution& s = first[t.start_label];
    EXPECT_LT((t.q[0] - s.q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(checker.ik().posture_name(t.start_label), "P" + std::to_string(int(t.start_label)));
    if ((t.q[0] - q0).cwiseAbs().maxCoeff() > 1e-9) continue;
    // The generating posture: every sample reached (FK within 1e-9), no rule 1 failure.
    ++followed;
    for (size_t i = 0; i < path.poses.size(); ++i) {
      EXPECT_FALSE(t.verdicts[i].rules & kRuleReach) << i;
      EXPECT_LT((fk(checker.robot(), data, t.q[i]).matrix() - path.poses[i].matrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  EXPECT_EQ(followed, 1);
  std::remove((folder + "/scene.json").c_str());
  rmdir(dir);
}
