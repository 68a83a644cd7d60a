// The controller's files through the C++ API (issue 30): the caps are an API argument
// (weldcpp::FileLimits), messages escape control characters, and a scene of 100,000
// objects finds each by name (the name index that made loading linear). Expected messages
// are written from docs/file_formats.md's rules.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "message_of.hpp"
#include "weldcpp/evaluation/seam_check.hpp"

using namespace weldcpp;

namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/weldcpp_seam_files_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string rows(int n) {
  std::string text = "t,x,y,z,qx,qy,qz,qw\n";
  for (int i = 0; i < n; ++i) text += std::to_string(i) + ",0.45,0,0.3,1,0,0,0\n";
  return text;
}

const char* kScene =
    R"({"format": "weldcpp-scene/1", "robot": {"base": {"xyz_m": [0, 0, 0]}, "mount": "MOUNT"}, "objects": [OBJECTS]})";

std::string scene_text(const std::string& objects, const std::string& mount) {
  std::string s = kScene;
  s.replace(s.find("OBJECTS"), 7, objects);
  s.replace(s.find("MOUNT"), 5, mount);
  return s;
}

std::string sphere(const std::string& name) {
  return R"({"name": ")" + name + R"(", "kind": "sphere", "radius_m": 0.01, "pose": {"xyz_m": [5, 5, 5]}})";
}

}  // namespace

TEST(SeamFiles, TheRowCapIsAnApiArgument) {
  const std::string file = temp_file("rows.csv", rows(4));
  FileLimits limits;
  limits.max_path_rows = 3;
  EXPECT_EQ(message_of([&] { read_path_file(file, limits); }),
            file + ":5: more than 3 rows (raise it with check_seam --max-path-rows N or FileLimits::max_path_rows)");
  limits.max_path_rows = 4;
  const SeamPath path = read_path_file(file, limits);
  EXPECT_EQ(path.poses.size(), 4u);
  EXPECT_EQ(path.file, file);
  EXPECT_DOUBLE_EQ(path.poses[3].translation().x(), 0.45);
  std::remove(file.c_str());
}

TEST(SeamFiles, TheLineAndSceneCapsAreApiArguments) {
  const std::string file = temp_file("line.csv", rows(2));
  FileLimits limits;
  limits.max_line_bytes = 19;  // the header's length: the rows ("0,0.45,0,0.3,1,0,0,0") are 20
  EXPECT_EQ(message_of([&] { read_path_file(file, limits); }),
            file + ":2: a line longer than 19 bytes (raise it with check_seam --max-line-bytes N or "
                   "FileLimits::max_line_bytes)");
  const std::string scene = temp_file("cap.json", scene_text(sphere("floor"), "floor"));
  limits.max_scene_bytes = 10;
  Scene s;
  SceneSetup setup;
  EXPECT_EQ(message_of([&] { read_scene_file(scene, s, setup, limits); }),
            scene + ": the scene file is larger than 10 bytes (raise it with check_seam --max-scene-bytes N or "
                    "FileLimits::max_scene_bytes)");
  std::remove(file.c_str());
  std::remove(scene.c_str());
}

TEST(SeamFiles, ControlCharactersAreEscapedInMessages) {
  const std::string file = temp_file("escape.json", scene_text(sphere("floor"), R"(\u001b[2J\u0007)"));
  Scene s;
  SceneSetup setup;
  const std::string message = message_of([&] { read_scene_file(file, s, setup); });
  EXPECT_EQ(message, file + ": robot.mount: no object named '\\x1b[2J\\x07'");
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
  std::remove(file.c_str());
}

TEST(SeamFiles, OneHundredThousandObjectsAreFoundByName) {
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += (i ? ", " : "") + sphere("s" + std::to_string(i));
  const std::string file = temp_file("many.json", scene_text(objects, "s99999"));
  Scene s;
  SceneSetup setup;
  read_scene_file(file, s, setup);
  ASSERT_EQ(s.objects().size(), 100000u);
  for (int i : {0, 1, 4242, 99998, 99999}) EXPECT_EQ(s.object_index("s" + std::to_string(i)), i);
  EXPECT_EQ(s.object_index("s100000"), -1);
  EXPECT_EQ(setup.mount, "s99999");
  EXPECT_EQ(message_of([&] { s.add_sphere("s4242", 0.01, Pose::Identity()); }),
            "name: the scene already has an object named 's4242'");
  std::remove(file.c_str());
}
