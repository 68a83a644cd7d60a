// Bad URDF input gives std::invalid_argument with a message that names the problem.
#include <gtest/gtest.h>

#include "weldcpp/model/robot.hpp"
#include "message_of.hpp"
#include "../src/model/xml_depth.hpp"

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

// issue 16: TinyXML recurses once per nested element; XML 50,000 deep overflowed the stack
// (SIGSEGV) inside urdf::parseURDF. The depth is now counted first, without recursion.
TEST(UrdfErrors, DeepXmlIsRefusedNotACrash) {
  const std::size_t n = 50000;
  std::string xml = "<robot name='x'>";
  for (std::size_t i = 0; i < n; ++i) xml += "<a>";
  for (std::size_t i = 0; i < n; ++i) xml += "</a>";
  xml += "</robot>";
  EXPECT_EQ(message_of([&] { Robot::from_urdf_string(xml, "a", "deep.urdf"); }),
            "deep.urdf: XML nested deeper than 64 levels");
  // Unclosed tags count as well (TinyXML recurses into them before it finds the error).
  std::string unclosed;
  for (std::size_t i = 0; i < n; ++i) unclosed += "<a>";
  EXPECT_EQ(message_of([&] { Robot::from_urdf_string(unclosed, "a", "open.urdf"); }),
            "open.urdf: XML nested deeper than 64 levels");
}

TEST(UrdfErrors, SixtyFourLevelsAreNotRefusedForDepth) {
  std::string xml = "<robot name='x'><link name='a'/>";
  for (int i = 0; i < 63; ++i) xml += "<x>";  // 64 with <robot>
  for (int i = 0; i < 63; ++i) xml += "</x>";
  xml += "</robot>";
  const auto m = message_of([&] { Robot::from_urdf_string(xml, "a", "ok.urdf"); });
  EXPECT_EQ(m.find("nested deeper"), std::string::npos) << m;
}

TEST(UrdfErrors, DepthCountHidesNoElement) {
  using weldcpp::xml_depth;
  EXPECT_EQ(xml_depth("<?xml version=\"1.0\"?><a><b/><c><d/></c></a>"), 3u);
  EXPECT_EQ(xml_depth("<a><!-- <b><b><b> --></a>"), 1u);  // a comment is text to TinyXML too
  EXPECT_EQ(xml_depth("<a x='<b>' y=\"/>\"><c/></a>"), 2u);  // so are quoted values
  // A comment opener inside a quoted value does not open a comment: <b><b> are counted.
  EXPECT_EQ(xml_depth("<a x=\"<!--\"><b><b></b></b><!-- --></a>"), 3u);
  // Declarations and DOCTYPE end at their first '>': what follows is counted.
  EXPECT_EQ(xml_depth("<?pi x='>'?><a><a></a></a>"), 2u);
  EXPECT_EQ(xml_depth("<!DOCTYPE r [ <!ELEMENT r ANY> ]><r><s/></r>"), 2u);
  EXPECT_GE(xml_depth("<a><![CDATA[<b>]]></a>"), 1u);  // may over-count, never under
  std::string deep;
  for (int i = 0; i < 1000; ++i) deep += "<a>";
  EXPECT_EQ(xml_depth(deep, 64), 65u);  // stops counting past the limit
}
