// The controller's scene file (docs/file_formats.md "Controller files"), read into a
// Scene and a SceneSetup. Every error names the file and the field (and the line, for
// what is found while parsing: strict_json.hpp); nothing is printed. The path and
// trajectory files (CSV) are in path_files.cpp.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "io/printable.hpp"
#include "io/strict_json.hpp"
#include "weldcpp/evaluation/seam_check.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& what) {
  throw std::invalid_argument(file + ": " + where + ": " + what);
}

std::string shown(double x, const char* format = "%.9g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// Numbers: finite, and checked field by field with the field's name in the error.
double number(const std::string& file, const Json& j, const std::string& where) {
  if (!j.is_number()) fail(file, where, "expected a number, got " + brief(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) fail(file, where, "expected a finite number");
  return x;
}

std::vector<double> numbers(const std::string& file, const Json& j, const std::string& where, size_t n) {
  if (!j.is_array() || j.size() != n)
    fail(file, where, "expected " + std::to_string(n) + " numbers, got " + brief(j));
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(number(file, j[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

double positive(const std::string& file, const Json& j, const std::string& where) {
  const double x = number(file, j, where);
  if (!(x > 0)) fail(file, where, "expected a positive number, got " + brief(j));
  return x;
}

std::string text(const std::string& file, const Json& j, const std::string& where) {
  if (!j.is_string()) fail(file, where, "expected a string, got " + brief(j));
  return j.get<std::string>();
}

// Every key of an object must be known: a misspelt key is an error, not a silent default.
void known_keys(const std::string& file, const Json& j, const std::string& where, const std::set<std::string>& keys,
                const std::set<std::string>& required = {}) {
  if (!j.is_object()) fail(file, where, "expected an object, got " + brief(j));
  for (const auto& item : j.items())
    if (!keys.count(item.key())) fail(file, where + "." + printable(item.key(), 40), "unknown key");
  for (const auto& k : required)
    if (!j.contains(k)) fail(file, where + "." + k, "missing");
}

// A unit quaternion (x, y, z, w): its norm within 1e-6 of 1 (then normalised).
Eigen::Quaterniond unit_quaternion(double x, double y, double z, double w, const std::string& file,
                                   const std::string& where) {
  Eigen::Quaterniond q(w, x, y, z);
  if (std::abs(q.norm() - 1.0) > 1e-6) fail(file, where, "not a unit quaternion (norm " + shown(q.norm()) + ")");
  return q.normalized();
}

Pose pose_of(const std::string& file, const Json& j, const std::string& where) {
  known_keys(file, j, where, {"xyz_m", "quat_xyzw"}, {"xyz_m"});
  Pose T = Pose::Identity();
  const std::vector<double> p = numbers(file, j["xyz_m"], where + ".xyz_m", 3);
  // issue 30: a far base was refused only when checked, as "base_pose: ...", naming no file.
  for (int a = 0; a < 3; ++a)
    if (!(std::abs(p[a]) <= kMaxLength))
      fail(file, where + ".xyz_m[" + std::to_string(a) + "]",
           "expected a coordinate within " + shown(kMaxLength, "%g") + " m, got " + shown(p[a]));
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  if (j.contains("quat_xyzw")) {
    const std::vector<double> q = numbers(file, j["quat_xyzw"], where + ".quat_xyzw", 4);
    T.linear() = unit_quaternion(q[0], q[1], q[2], q[3], file, where + ".quat_xyzw").toRotationMatrix();
  }
  return T;
}

void read_object(const std::string& file, const std::string& folder, const Json& o, const std::string& where,
                 Scene& scene) {
  if (!o.is_object()) fail(file, where, "expected an object, got " + brief(o));
  if (!o.contains("kind")) fail(file, where + ".kind", "missing");
  const std::string kind = text(file, o["kind"], where + ".kind");
  std::set<std::string> keys = {"name", "kind", "pose", "workpiece"};
  if (kind == "box")
    keys.insert("size_m");
  else if (kind == "cylinder")
    keys.insert({"radius_m", "length_m"});
  else if (kind == "sphere")
    keys.insert("radius_m");
  else if (kind == "mesh")
    keys.insert({"path", "scale"});
  else
    fail(file, where + ".kind", "expected box, cylinder, sphere or mesh, got '" + printable(kind, 40) + "'");
  std::set<std::string> required = keys;
  required.erase("workpiece");
  required.erase("scale");
  known_keys(file, o, where, keys, required);
  const std::string name = text(file, o["name"], where + ".name");
  if (scene.object_index(name) >= 0) fail(file, where + ".name", "a second object named '" + printable(name) + "'");
  const Pose pose = pose_of(file, o["pose"], where + ".pose");
  bool workpiece = true;
  if (o.contains("workpiece")) {
    if (!o["workpiece"].is_boolean()) fail(file, where + ".workpiece", "expected true or false, got " + brief(o["workpiece"]));
    workpiece = o["workpiece"].get<bool>();
  }
  try {
    if (kind == "box") {
      const std::vector<double> s = numbers(file, o["size_m"], where + ".size_m", 3);
      for (double x : s)
        if (!(x > 0)) fail(file, where + ".size_m", "expected 3 positive numbers");
      scene.add_box(name, Eigen::Vector3d(s[0], s[1], s[2]), pose, workpiece);
    } else if (kind == "cylinder") {
      scene.add_cylinder(name, positive(file, o["radius_m"], where + ".radius_m"),
                         positive(file, o["length_m"], where + ".length_m"), pose, workpiece);
    } else if (kind == "sphere") {
      scene.add_sphere(name, positive(file, o["radius_m"], where + ".radius_m"), pose, workpiece);
    } else {
      std::string path = text(file, o["path"], where + ".path");
      // issue 30: a NUL would end the path early (another file read); a path is echoed in
      // the mesh loader's messages, so it is bounded (PATH_MAX on Linux).
      if (path.find('\0') != std::string::npos) fail(file, where + ".path", "contains a NUL character");
      if (path.size() > 4096) fail(file, where + ".path", "longer than 4096 bytes");
      if (!path.empty() && path[0] != '/') path = folder + path;  // relative to the scene file
      const double scale = o.contains("scale") ? positive(file, o["scale"], where + ".scale") : 1.0;
      scene.add_mesh(name, path, pose, Eigen::Vector3d::Constant(scale), workpiece);
    }
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.rfind(file + ":", 0) == 0) throw;
    fail(file, where, msg);  // e.g. a missing or corrupt mesh: the message names its path
  }
}

void read_check(const std::string& file, const Json& j, EvaluationRequest& r) {
  known_keys(file, j, "check", {"margin_m", "singularity_margin_deg", "jump_tol_deg", "free_spin", "spin_step_deg",
                                "spin_objective", "threads"});
  auto in = [&](const char* key, double lo, double hi) {
    const double x = number(file, j[key], std::string("check.") + key);
    if (!(x >= lo && x <= hi))
      fail(file, std::string("check.") + key,
           "expected a value in [" + shown(lo) + ", " + shown(hi) + "], got " + shown(x));
    return x;
  };
  if (j.contains("margin_m")) r.collision.margin = in("margin_m", 0.0, 1.0);
  if (j.contains("singularity_margin_deg")) r.singularity_margin_deg = in("singularity_margin_deg", 0.0, 90.0);
  if (j.contains("jump_tol_deg")) r.jump_tol_rad = in("jump_tol_deg", 1e-6, 180.0) * M_PI / 180.0;
  if (j.contains("spin_step_deg")) r.spin_step_deg = in("spin_step_deg", kMinSpinStepDeg, 180.0);  // validate.hpp
  if (j.contains("threads")) {
    // As a 64-bit number: get<unsigned>() wrapped 4294967297 to 1, accepted (issue 30).
    const Json& t = j["threads"];
    if (!t.is_number_unsigned() || t.get<std::uint64_t>() > kMaxThreads)
      fail(file, "check.threads", "expected a whole number in [0, 1024] (0: one per core), got " + brief(t));
    r.threads = unsigned(t.get<std::uint64_t>());
  }
  if (j.contains("free_spin") && !j["free_spin"].is_boolean())
    fail(file, "check.free_spin", "expected true or false, got " + brief(j["free_spin"]));
  if (j.contains("spin_objective")) {
    const std::string o = text(file, j["spin_objective"], "check.spin_objective");
    if (o == "longest_run")
      r.spin_objective = SpinObjective::kLongestRun;
    else if (o == "lowest_speed_ratio")
      r.spin_objective = SpinObjective::kLowestSpeedRatio;
    else
      fail(file, "check.spin_objective", "expected longest_run or lowest_speed_ratio, got '" + printable(o, 40) + "'");
  }
}

void read_scene(const std::string& file, Scene& scene, SceneSetup& setup, const FileLimits& limits) {
  const Json j =
      read_json_file(file, limits.max_scene_bytes, "raise it with check_seam --max-scene-bytes N or FileLimits::max_scene_bytes");
  known_keys(file, j, "(top level)", {"format", "robot", "objects", "check"}, {"format", "robot", "objects"});
  if (text(file, j["format"], "format") != "weldcpp-scene/1")
    fail(file, "format", "expected \"weldcpp-scene/1\", got " + brief(j["format"]));
  const std::string folder = file.find('/') == std::string::npos ? "" : file.substr(0, file.rfind('/') + 1);
  const Json& objects = j["objects"];
  if (!objects.is_array()) fail(file, "objects", "expected a list of objects, got " + brief(objects));
  for (size_t i = 0; i < objects.size(); ++i)
    read_object(file, folder, objects[i], "objects[" + std::to_string(i) + "]", scene);
  const Json& robot = j["robot"];
  known_keys(file, robot, "robot", {"base", "mount", "tool"}, {"base"});
  setup.base = pose_of(file, robot["base"], "robot.base");
  if (robot.contains("tool")) {
    setup.tool = text(file, robot["tool"], "robot.tool");
    if (setup.tool.size() > 256) fail(file, "robot.tool", "longer than 256 bytes (a URDF link name)");
  }
  if (robot.contains("mount")) {
    setup.mount = text(file, robot["mount"], "robot.mount");
    if (scene.object_index(setup.mount) < 0)
      fail(file, "robot.mount", "no object named '" + printable(setup.mount) + "'");
  }
  setup.request.collision.mount = setup.mount;
  if (j.contains("check")) {
    read_check(file, j["check"], setup.request);
    if (j["check"].contains("free_spin")) setup.free_spin = j["check"]["free_spin"].get<bool>();
  }
}

}  // namespace

void read_scene_file(const std::string& file, Scene& scene, SceneSetup& setup, const FileLimits& limits) {
  try {
    read_scene(file, scene, setup, limits);
  } catch (const std::invalid_argument& e) {
    // issue 30: the file name, a mesh path or a message from below may hold control
    // characters; one line of bounded length.
    throw std::invalid_argument(printable(e.what(), 1000));
  }
}

}  // namespace weldcpp
