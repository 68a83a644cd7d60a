// Joint position limits, rule 0 of feasibility (spec/robots.md "Joint position limits"), from
// C++ alone: the URDF's revolute <limit lower upper> is read (an empty range is refused by
// joint name), and both the engine and the controller's SeamChecker fail rule 0 at the
// sample where joint 1 leaves its range. The oracle is by hand: the path turns a tool pose
// about the base's z axis (joint 1's axis), so joint 1 turns by the same angle and no other
// joint moves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "message_of.hpp"
#include "weldcpp/evaluation/evaluation.hpp"
#include "weldcpp/model/kinematics.hpp"
#include "weldcpp/evaluation/seam_check.hpp"

using namespace weldcpp;

namespace {

std::string puma_text() {
  std::ifstream in(std::string(WELDCPP_URDF_DIR) + "/puma_like.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The PUMA-like URDF with `joint` revolute and the given limit attributes ("" for none).
std::string limited(const std::string& joint, const std::string& attributes) {
  std::string text = puma_text();
  const std::string head = "<joint name=\"" + joint + "\" type=\"continuous\">";
  const size_t at = text.find(head);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, head.size(), "<joint name=\"" + joint + "\" type=\"revolute\">");
  const size_t limit = text.find("<limit ", at);
  text.insert(limit + 7, attributes);
  return text;
}

Pose rot_z(double a) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

constexpr int kSamples = 241;
constexpr double kTurn = M_PI / 2;
const Vector6d kQ0 = (Vector6d() << 2.5, 0.6, -0.9, 0.4, 1.0, 0.2).finished();  // no self-collision

// kSamples tool poses: fk(kQ0) turned about the base z axis by 0..kTurn, at 0.2 rad/s.
SeamPath turning_path(const Robot& robot) {
  RobotData data(robot);
  const Pose T0 = fk(robot, data, kQ0);
  SeamPath path;
  for (int i = 0; i < kSamples; ++i) {
    const double phi = kTurn * i / (kSamples - 1);
    path.poses.push_back(rot_z(phi) * T0);
    path.times.push_back(phi / 0.2);
  }
  return path;
}

// The first sample at which joint 1, from q1 at the first sample, is above `upper`.
int first_above(double q1, double upper) {
  for (int i = 0; i < kSamples; ++i)
    if (q1 + kTurn * i / (kSamples - 1) > upper) return i;
  return -1;
}

}  // namespace

TEST(JointLimits, ReadFromRevoluteJoints) {
  const Robot r = Robot::from_urdf_string(limited("joint3", "lower=\"-2.5\" upper=\"1.25\" "));
  EXPECT_EQ(r.position_lower()[2], -2.5);
  EXPECT_EQ(r.position_upper()[2], 1.25);
  EXPECT_TRUE(r.has_position_limits());
  for (int j : {0, 1, 3, 4, 5}) {
    EXPECT_TRUE(std::isinf(r.position_lower()[j]) && r.position_lower()[j] < 0) << j;
    EXPECT_TRUE(std::isinf(r.position_upper()[j]) && r.position_upper()[j] > 0) << j;
  }
  EXPECT_FALSE(Robot::from_urdf_string(puma_text()).has_position_limits());  // continuous joints
}

TEST(JointLimits, AnEmptyRangeNamesTheJoint) {
  const std::string reversed = limited("joint5", "lower=\"1\" upper=\"-1\" ");
  auto m = message_of([&] { Robot::from_urdf_string(reversed, "weld_tip", "r.urdf"); });
  EXPECT_NE(m.find("r.urdf: joint 'joint5': <limit lower=\"1\" upper=\"-1\"> expected lower < upper"),
            std::string::npos)
      << m;
  m = message_of([] { Robot::from_urdf_string(limited("joint2", ""), "weld_tip", "r.urdf"); });  // both default to 0
  EXPECT_NE(m.find("joint 'joint2': <limit lower=\"0\" upper=\"0\"> expected lower < upper"), std::string::npos) << m;
}

TEST(JointLimits, TheEngineFailsRuleZeroWhereJointOneLeavesItsRange) {
  const double upper = 3.6;  // past pi: the wrapped IK value there is about -2.7, so only the unwrapped angle says
  const Robot robot = Robot::from_urdf_string(limited("joint1", "lower=\"-1\" upper=\"3.6\" "));
  const IkSolver ik(robot);
  const SeamPath path = turning_path(robot);
  const auto tracks = evaluate_path(EvaluationContext{robot, ik}, path.poses, path.times, Pose::Identity(),
                                    EvaluationRequest{});
  ASSERT_EQ(tracks.size(), 8u);
  int crossing = 0;
  for (const PostureTrack& t : tracks) {
    const int k = first_above(t.q[0][0], upper);
    for (int i = 0; i < kSamples; ++i) {
      const SampleVerdict& v = t.verdicts[size_t(i)];
      const bool out = k >= 0 && i >= k;
      EXPECT_EQ((v.rules & kRuleLimit) != 0, out) << posture_name(t.start_label) << " at " << i;
      EXPECT_EQ(v.limit_joint, out ? 0 : -1);
      EXPECT_EQ(v.rules & ~kRuleLimit, 0);
    }
    if (k < 0) continue;
    ++crossing;
    const PostureFailure f = first_failure(t);
    EXPECT_EQ(f.rule, kRuleLimit);
    EXPECT_EQ(f.sample, k);
    EXPECT_EQ(f.joint, 0);
    EXPECT_STREQ(rule_name(f.rule), "joint limit");
  }
  EXPECT_EQ(crossing, 4);  // the shoulder-front postures (joint 1 from 2.5 rad)
}

TEST(JointLimits, TheSeamCheckerAppliesRuleZero) {
  char dir[] = "/tmp/weldcpp_limitsXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string folder = dir;
  {
    std::ofstream(folder + "/robot.urdf") << limited("joint1", "lower=\"-1\" upper=\"3.6\" ");
    std::ofstream(folder + "/scene.json")
        << R"({"format": "weldcpp-scene/1", "robot": {"base": {"xyz_m": [0, 0, 0]}}, "objects": []})";
  }
  const SeamChecker checker(folder + "/robot.urdf", folder + "/scene.json");
  const SeamPath path = turning_path(checker.robot());
  {
    std::ofstream csv(folder + "/path.csv");
    csv << "t,x,y,z,qx,qy,qz,qw\n";
    char line[256];
    for (size_t i = 0; i < path.poses.size(); ++i) {
      const Eigen::Quaterniond q(path.poses[i].linear());
      const Eigen::Vector3d p = path.poses[i].translation();
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", path.times[i], p.x(), p.y(),
                    p.z(), q.x(), q.y(), q.z(), q.w());
      csv << line;
    }
  }
  const auto tracks = checker.check(read_path_file(folder + "/path.csv"));
  ASSERT_EQ(tracks.size(), 8u);
  int crossing = 0;
  for (const PostureTrack& t : tracks) {
    const int k = first_above(t.q[0][0], 3.6);
    const PostureFailure f = first_failure(t);
    if (k < 0) {
      EXPECT_EQ(f.rule, 0) << posture_name(t.start_label);  // feasible everywhere
      continue;
    }
    ++crossing;
    EXPECT_EQ(f.rule, kRuleLimit);
    EXPECT_EQ(f.sample, k);
    EXPECT_EQ(f.joint, 0);
  }
  EXPECT_EQ(crossing, 4);
  for (const char* f : {"/robot.urdf", "/scene.json", "/path.csv"}) std::remove((folder + f).c_str());
  rmdir(dir);
}
