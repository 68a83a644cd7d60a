#pragma once
// The whole seam check a welding controller embeds, with no Python: the robot (URDF) and
// the scene (a JSON file: meshes through assimp, primitives, the base and its mount) loaded
// once, then paths (a CSV file of tool poses and times) checked by evaluate_path. The file
// formats are documented in the README ("Controller files"); they are read here and
// nowhere else in C++ (python/weldcpp/export.py writes them).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "weldcpp/evaluation/evaluation.hpp"

namespace weldcpp {

// What the scene file says besides its objects: where the robot is clamped, the scene
// object it is mounted on, its tool frame, and the check's parameters (EvaluationRequest:
// margin, singularity margin, jump tolerance, free spin, spin step and objective).
struct SceneSetup {
  Pose base = Pose::Identity();
  std::string mount;
  std::string tool = "weld_tip";
  bool free_spin = false;  // evaluate_path_free_spin instead of evaluate_path
  EvaluationRequest request;
};

// Caps on what the controller's files may hold (issue 30: a path of 10^7 rows ended in
// std::bad_alloc at 2.6 GB, naming no file). A file past one is refused with the file, the
// line and how to raise it, before more of it is read. Raise them here, or with
// check_seam's --max-path-rows, --max-line-bytes and --max-scene-bytes.
struct FileLimits {
  std::size_t max_path_rows = 200000;  // a check holds ~3.5 KB per row: ~0.7 GB
  std::size_t max_line_bytes = 4096;  // a path row is about 200 bytes
  std::size_t max_scene_bytes = std::size_t(64) << 20;  // 100,000 boxes as exported: 26 MB
};

// Reads a scene file into `scene` and `setup`. Throws std::invalid_argument naming the
// file and the field ("scene.json: objects[2].size_m: expected 3 positive numbers"), and
// the line for what is found while parsing ("scene.json:12: objects[0].name: a second key
// 'name'"); JSON nested deeper than 32 levels is refused while parsing. Control
// characters in messages are escaped (\x1b).
void read_scene_file(const std::string& file, Scene& scene, SceneSetup& setup, const FileLimits& limits = {});

// A path: tool poses in the world and their times (s), and the file it was read from
// (read_path_file; SeamChecker::check names it in its errors).
struct SeamPath {
  std::vector<Pose> poses;
  std::vector<double> times;
  std::string file;
};

// Reads a path file (CSV with the header t,x,y,z,qx,qy,qz,qw: metres, a unit quaternion,
// strictly increasing times; exactly 8 plain decimals a row). Throws std::invalid_argument
// naming the file, the line and the field ("path.csv:7: qw: not a number: 'abc' ...").
SeamPath read_path_file(const std::string& file, const FileLimits& limits = {});

// Why a posture fails: the rule that ends its longest feasible interval (or, when that
// interval reaches the end of the path, the one just before it starts; without a feasible
// sample, the first sample's), with its joint (joint limit, speed, torque), singular family
// or pair. rule = 0 (no bit; not to be confused with the rule numbered 0, joint limits,
// whose bit is kRuleLimit): the posture is feasible.
struct PostureFailure {
  std::uint8_t rule = 0;  // one Rule bit, in the order joint limit, reach, collision, singular, speed, torque
  int sample = -1;
  int joint = -1;  // 0-based, joint limit, speed and torque
  int family = -1;  // SingularFamily
  bool cuspidal = false;  // reach: a cuspidal change of solution (SampleVerdict::cuspidal)
  CollisionPair pair;
};
PostureFailure first_failure(const PostureTrack& track);
const char* rule_name(std::uint8_t rule);  // "joint limit", "reach", "collision", ...

// The posture to run: a feasible one with the lowest mean torque (then speed), else the one
// with the highest feasible fraction (then the longest feasible interval); -1 if none.
int best_posture(const std::vector<PostureTrack>& tracks);

// Writes a posture's joint trajectory as CSV: t, q1..q6 (rad), qd1..qd6 (rad/s),
// tau1..tau6 (N m), x_m, y_m, z_m (the tool point), feasible (0/1), full precision. It is
// written to FILE.partial and renamed to FILE when complete.
void write_trajectory_file(const std::string& file, const PostureTrack& track, const SeamPath& path);

// The robot, its IK, the scene and its collision model, built once from the files.
class SeamChecker {
 public:
  SeamChecker(const std::string& urdf_file, const std::string& scene_file, const FileLimits& limits = {});
  // Throws std::invalid_argument "PATH_FILE: poses[2]: ..." for what the checks refuse.
  std::vector<PostureTrack> check(const SeamPath& path) const;
  const Robot& robot() const { return *robot_; }
  const IkSolver& ik() const { return *ik_; }  // its posture names: ik().posture_name(label)
  const Scene& scene() const { return *scene_; }
  const SceneSetup& setup() const { return setup_; }

 private:
  SceneSetup setup_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<Robot> robot_;
  std::unique_ptr<IkSolver> ik_;
  std::unique_ptr<RobotCollisionModel> model_;
};

}  // namespace weldcpp
