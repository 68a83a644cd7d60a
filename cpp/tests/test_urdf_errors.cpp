// Bad URDF input gives std::invalid_argument with a message that names the problem.
#include <gtest/gtest.h>

#include "weldcpp/robot.hpp"
#include "message_of.hpp"

using weldcpp::Robot;

namespace {
const std::string kUrdf = std::string(WELDCPP_URDF_DIR) + "/ur_like.urdf";
}  // namespace

TEST(UrdfErrors, MissingFile) {
  EXPECT_NE(message_of([] { Robot::from_urdf_file("/nonexistent/robot.urdf"); }).find("/nonexistent/robot.urdf"),
            std::string::npos);
}

TEST(UrdfErrors, Malformed) {
  const auto m = message_of([] { Robot::from_urdf_string("<robot name='x'><link name='a'>", "a", "bad.urdf"); });
  EXPECT_NE(m.find("bad.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("not a valid URDF"), std::string::npos) << m;
}

TEST(UrdfErrors, UnknownTool) {
  const auto m = message_of([] { Robot::from_urdf_file(kUrdf, "no_such_link"); });
  EXPECT_NE(m.find("unknown tool frame 'no_such_link'"), std::string::npos) << m;
}

TEST(UrdfErrors, TooFewJoints) {
  const auto m = message_of([] { Robot::from_urdf_file(kUrdf, "link3"); });
  EXPECT_NE(m.find("has 3 revolute joints, expected 6"), std::string::npos) << m;
}

TEST(UrdfErrors, PrismaticJoint) {
  const std::string xml = R"(<robot name="p"><link name="a"/><link name="b"/>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1" velocity="1" effort="1"/></joint></robot>)";
  const auto m = message_of([&] { Robot::from_urdf_string(xml, "b"); });
  EXPECT_NE(m.find("joint 'slide' is prismatic"), std::string::npos) << m;
}
