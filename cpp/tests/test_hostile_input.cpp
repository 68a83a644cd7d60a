// issue 16 from C++ alone (a controller's use): the validation layer at the entry points,
// no exception escaping a worker thread, the stop flag, and URDF trees. Every error is a
// std::invalid_argument whose message names the argument; each expected value is derived
// by hand here (rotations from cos/sin, a det -1 reflection), not taken from the code.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <thread>

#include "weldcpp/evaluation/evaluation.hpp"
#include "weldcpp/parallel.hpp"
#include "weldcpp/io/validate.hpp"
#include "message_of.hpp"

using namespace weldcpp;

namespace {
const std::string kUrdf = std::string(WELDCPP_URDF_DIR) + "/ur_like.urdf";

std::string urdf_text() {
  std::ifstream in(kUrdf);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Rz(a) written out by hand, row-major 4x4, translation (0.4, 0.1, 0.3).
std::array<double, 16> rz(double a) {
  return {std::cos(a), -std::sin(a), 0, 0.4, std::sin(a), std::cos(a), 0, 0.1, 0, 0, 1, 0.3, 0, 0, 0, 1};
}

struct Fixture {
  Robot robot = Robot::from_urdf_file(kUrdf);
  IkSolver ik{robot};
  RobotData data{robot};
  std::vector<Pose> poses;
  std::vector<double> times;
  Fixture() {
    const Vector6d q0 = (Vector6d() << 0.1, -1.2, 1.3, -0.5, 1.0, 0.2).finished();
    for (int i = 0; i < 20; ++i) {
      poses.push_back(fk(robot, data, q0 + Vector6d::Constant(0.002 * i)));
      times.push_back(0.1 * i);
    }
  }
  EvaluationContext ctx() const { return EvaluationContext{robot, ik, nullptr, nullptr}; }
};
}  // namespace

TEST(Validate, RotationWithin1e9) {
  const auto ok = rz(0.7);
  const Pose p = checked_pose(ok.data(), "pose");
  EXPECT_DOUBLE_EQ(p.linear()(1, 0), std::sin(0.7));
  EXPECT_DOUBLE_EQ(p.translation().x(), 0.4);
  auto scaled = ok;  // R^T R - I = 2e-8 on the diagonal: beyond 1e-9
  for (int i : {0, 1, 2, 4, 5, 6, 8, 9, 10}) scaled[i] *= 1 + 1e-8;
  EXPECT_NE(message_of([&] { checked_pose(scaled.data(), "pose"); }).find("pose: expected a rotation matrix"),
            std::string::npos);
  auto reflected = ok;  // det -1, orthonormal
  for (int i : {2, 6, 10}) reflected[i] = -reflected[i];
  EXPECT_NE(message_of([&] { checked_pose(reflected.data(), "base_pose"); }).find("det = -1"), std::string::npos);
  auto last_row = ok;
  last_row[12] = 1e-300;  // "last rows exact"
  EXPECT_NE(message_of([&] { checked_pose(last_row.data(), "pose"); }).find("exactly (0, 0, 0, 1)"),
            std::string::npos);
  auto nan = ok;
  nan[5] = std::nan("");
  EXPECT_NE(message_of([&] { checked_pose(nan.data(), "poses[3]"); }).find("poses[3]: expected finite values"),
            std::string::npos);
  auto far = ok;
  far[3] = 1e300;
  EXPECT_NE(message_of([&] { checked_pose(far.data(), "pose"); }).find("translation within"), std::string::npos);
}

TEST(Validate, RangesNameTheArgument) {
  EXPECT_EQ(message_of([] { require_range(std::nan(""), "margin", 0, 1, "a distance in metres"); }),
            "margin: expected a distance in metres in [0, 1], got nan");
  EXPECT_EQ(message_of([] { require_length(0.0, "box size"); }),
            "box size: expected a length in metres in (0, 1e+06], got 0");
  EXPECT_EQ(message_of([] { require_range(0.5, "x", 0, 1, "y"); }), "<no exception>");
  const double v[3] = {0, 1, INFINITY};
  EXPECT_EQ(message_of([&] { require_finite(v, 3, "q"); }), "q[2]: expected a finite number, got inf");
}

TEST(Validate, EvaluatePathRejectsBadRequestsBeforeAnyThread) {
  const Fixture f;
  auto msg = [&](const std::function<void(EvaluationRequest&)>& set) {
    EvaluationRequest r;
    set(r);
    return message_of([&] { evaluate_path(f.ctx(), f.poses, f.times, Pose::Identity(), r); });
  };
  // issue 16: margin inf ended in std::terminate (an exception escaping a worker thread).
  EXPECT_NE(msg([](auto& r) { r.collision.margin = INFINITY; }).find("margin: expected"), std::string::npos);
  // A NaN compares false: it switched the rule off.
  EXPECT_NE(msg([](auto& r) { r.singularity_margin_deg = std::nan(""); }).find("singularity_margin_deg: expected"),
            std::string::npos);
  EXPECT_NE(msg([](auto& r) { r.jump_tol_rad = std::nan(""); }).find("jump_tol_deg: expected"), std::string::npos);
  EXPECT_NE(msg([](auto& r) { r.jump_tol_rad = 0; }).find("jump_tol_deg: expected"), std::string::npos);
  EXPECT_NE(msg([](auto& r) { r.threads = 100000; }).find("threads: expected"), std::string::npos);
  EXPECT_EQ(msg([](auto&) {}), "<no exception>");
  auto bad = f.poses;
  bad[7].linear() *= 1.5;
  EXPECT_NE(message_of([&] { evaluate_path(f.ctx(), bad, f.times, Pose::Identity(), EvaluationRequest{}); })
                .find("poses[7]: expected a rotation matrix"),
            std::string::npos);
  EvaluationRequest fine;
  fine.spin_step_deg = 0.01;
  EXPECT_NE(message_of([&] { evaluate_path_free_spin(f.ctx(), f.poses, f.times, Pose::Identity(), fine); })
                .find("spin_step_deg: expected"),
            std::string::npos);
}

TEST(Validate, TimeStepsOfAtLeastOneNanosecond) {
  // audit gap 8: steps of 5e-324 s overflowed the joint speeds ("qd: expected finite ...").
  const Fixture f;
  std::vector<double> tiny(f.times.size());
  for (size_t i = 0; i < tiny.size(); ++i) tiny[i] = double(i) * 5e-324;
  EXPECT_EQ(message_of([&] { require_path(f.poses, tiny); }),
            "times: expected steps of at least 1e-09 s, got times[1] - times[0] = 4.94066e-324");
  for (size_t i = 0; i < tiny.size(); ++i) tiny[i] = double(i) * 2e-9;  // 2 ns apart: allowed
  EXPECT_EQ(message_of([&] { require_path(f.poses, tiny); }), "<no exception>");
}

TEST(Validate, FreeSpinStatesCappedBeforeAllocating) {
  // 1e6 samples every 1 degree: 1e6 * (360 + 2) * 8 states, above 4e7.
  EXPECT_NE(message_of([] { require_free_spin_size(1000000, 1.0); }).find("poses: the free spin over 1000000"),
            std::string::npos);
  EXPECT_EQ(message_of([] { require_free_spin_size(1000, 10.0); }), "<no exception>");
}

// audit gap 5: the IkSolver entry points themselves (a controller calls them directly, not
// through evaluate_path or the bindings, which validated before).
TEST(Validate, IkSolveRefusesWhatIsNotARigidPose) {
  const Fixture f;
  const Pose X = f.poses[3];
  IkSolutions s;
  f.ik.solve(X, s);
  ASSERT_GT(s.count, 0);
  Pose scaled = X;  // was: 4 "solutions" whose FK is far from the pose
  scaled.linear() *= 1.5;
  EXPECT_NE(message_of([&] { f.ik.solve(scaled, s); }).find("tool_in_base: expected a rotation matrix"),
            std::string::npos);
  Pose reflected = X;  // orthonormal, det -1
  reflected.linear().col(0) *= -1.0;
  EXPECT_NE(message_of([&] { f.ik.solve(reflected, s); }).find("det = -1"), std::string::npos);
  Pose nan = X;  // was: count 0, as if unreachable
  nan.translation().x() = std::nan("");
  EXPECT_EQ(message_of([&] { f.ik.solve(nan, s); }), "tool_in_base: expected finite values, got NaN or inf");
  Pose far = X;  // far, but a pose: unreachable, no error
  far.translation().x() = 1e7;
  EXPECT_EQ(message_of([&] { f.ik.solve(far, s); }), "<no exception>");
  EXPECT_EQ(s.count, 0);
}

TEST(Validate, SingularityOfNonFiniteJointsIsAnError) {
  const Fixture f;
  Vector6d q = (Vector6d() << 0.1, -1.2, 1.3, -0.5, 1.0, 0.2).finished();
  EXPECT_EQ(message_of([&] { f.ik.singularity(q); }), "<no exception>");
  q[4] = std::nan("");  // was: min() = nan, is_singular false
  EXPECT_EQ(message_of([&] { f.ik.singularity(q); }), "q[4]: expected a finite number, got nan");
  EXPECT_EQ(message_of([&] { f.ik.is_singular(q); }), "q[4]: expected a finite number, got nan");
  q[4] = 1.0;
  EXPECT_EQ(message_of([&] { f.ik.is_singular(q, std::nan("")); }),
            "margin_deg: expected an angle in degrees in [0, 90], got nan");
  EXPECT_EQ(message_of([&] { f.ik.is_singular(q, -1.0); }),
            "margin_deg: expected an angle in degrees in [0, 90], got -1");
  q[4] = 0.0;  // theta_5 = 0: on the wrist family
  EXPECT_TRUE(f.ik.is_singular(q, 6.0));
}

TEST(Parallel, WorkerExceptionsReachTheCaller) {
  // Every chunk but the caller's throws on a worker thread: without the catch, std::terminate.
  std::atomic<int> ran{0};
  try {
    parallel_for(
        64,
        [&](std::ptrdiff_t begin, std::ptrdiff_t) {
          ++ran;
          if (begin > 0) throw std::invalid_argument("chunk " + std::to_string(begin));
        },
        1, 4);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("chunk ", 0), 0u);
  }
  EXPECT_EQ(ran.load(), 4);  // every chunk ran and was joined before the rethrow
  parallel_for(0, [&](std::ptrdiff_t, std::ptrdiff_t) { FAIL() << "body called for n = 0"; });
}

TEST(Parallel, StopFlagEndsAnEvaluation) {
  const Fixture f;
  std::atomic<bool> stop{true};
  EvaluationRequest r;
  r.stop = &stop;
  EXPECT_THROW(evaluate_path(f.ctx(), f.poses, f.times, Pose::Identity(), r), Interrupted);
  EXPECT_THROW(evaluate_path_free_spin(f.ctx(), f.poses, f.times, Pose::Identity(), r), Interrupted);
  stop = false;
  EXPECT_FALSE(evaluate_path(f.ctx(), f.poses, f.times, Pose::Identity(), r).empty());
}

TEST(UrdfTree, KinematicLoopIsRefused) {
  // Joint 1 hung under link 6: urdfdom keeps base_link as the root, and walking up from
  // the tool looped forever.
  const std::string loop = std::regex_replace(urdf_text(), std::regex("<parent link=\"base_link\"/>\\s*<child link=\"link1\"/>"),
                                              "<parent link=\"link6\"/><child link=\"link1\"/>");
  const auto m = message_of([&] { Robot::from_urdf_string(loop, "weld_tip", "loop.urdf"); });
  EXPECT_NE(m.find("loop.urdf: links not connected to the root link 'base_link'"), std::string::npos) << m;
  EXPECT_NE(m.find("link1"), std::string::npos) << m;
}

TEST(UrdfTree, TwoChainsToALinkAreRefused) {
  std::string xml = urdf_text();
  xml.replace(xml.rfind("</robot>"), 8,
              "<joint name=\"extra\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"link3\"/></joint></robot>");
  const auto m = message_of([&] { Robot::from_urdf_string(xml); });
  EXPECT_NE(m.find("link 'link3' is the child of two joints ('extra' and 'joint3')"), std::string::npos) << m;
}

TEST(UrdfTree, DroppedElementsAreErrors) {
  // urdfdom drops an inertial it cannot parse and returns the model (the link loses its mass).
  const std::string nan_mass =
      std::regex_replace(urdf_text(), std::regex("<mass value=\"[^\"]*\""), "<mass value=\"nan\"",
                         std::regex_constants::format_first_only);
  const auto m = message_of([&] { Robot::from_urdf_string(nan_mass); });
  EXPECT_NE(m.find("invalid URDF element"), std::string::npos) << m;
  EXPECT_NE(m.find("inertial element for Link [link1]"), std::string::npos) << m;
  const std::string nan_box = std::regex_replace(urdf_text(), std::regex("<box size=\"[^\"]*\""),
                                                 "<box size=\"nan 0.1 0.1\"", std::regex_constants::format_first_only);
  EXPECT_NE(message_of([&] { Robot::from_urdf_string(nan_box); }).find("collision element for Link ["),
            std::string::npos);
}
