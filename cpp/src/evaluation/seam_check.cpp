// The controller's seam check (weldcpp/evaluation/seam_check.hpp): the robot, IK, scene and collision
// model built once; a path checked by the feasibility engine; the verdict summarised as
// the first failure and the posture to run.
#include "weldcpp/evaluation/seam_check.hpp"

#include "io/printable.hpp"

namespace weldcpp {

const char* rule_name(std::uint8_t rule) {
  switch (rule) {
    case kRuleLimit: return "joint limit";
    case kRuleReach: return "reach";
    case kRuleCollision: return "collision";
    case kRuleSingular: return "singularity";
    case kRuleSpeed: return "speed";
    case kRuleTorque: return "torque";
    default: return "none";
  }
}

PostureFailure first_failure(const PostureTrack& t) {
  PostureFailure f;
  const int n = int(t.verdicts.size());
  int i = -1;
  if (t.interval_begin < 0) {
    for (int k = 0; k < n && i < 0; ++k)
      if (!t.verdicts[size_t(k)].feasible()) i = k;
  } else if (t.interval_end + 1 < n) {
    i = t.interval_end + 1;
  } else if (t.interval_begin > 0) {
    i = t.interval_begin - 1;
  }
  if (i < 0) return f;  // feasible everywhere
  const SampleVerdict& v = t.verdicts[size_t(i)];
  f.sample = i;
  for (const std::uint8_t bit : {kRuleLimit, kRuleReach, kRuleCollision, kRuleSingular, kRuleSpeed, kRuleTorque})
    if (v.rules & bit) {
      f.rule = bit;
      break;
    }
  if (f.rule == kRuleLimit) f.joint = v.limit_joint;
  if (f.rule == kRuleReach) f.cuspidal = v.cuspidal;
  if (f.rule == kRuleSpeed) f.joint = v.speed_joint;
  if (f.rule == kRuleTorque) f.joint = v.torque_joint;
  if (f.rule == kRuleSingular) f.family = v.family;
  if (f.rule == kRuleCollision) f.pair = v.pair;
  return f;
}

int best_posture(const std::vector<PostureTrack>& tracks) {
  int best = -1;
  auto length = [](const PostureTrack& t) { return t.interval_begin < 0 ? 0 : t.interval_end - t.interval_begin + 1; };
  for (int i = 0; i < int(tracks.size()); ++i) {
    if (best < 0) {
      best = i;
      continue;
    }
    const PostureTrack &a = tracks[size_t(i)], &b = tracks[size_t(best)];
    if (a.feasible_fraction != b.feasible_fraction) {
      if (a.feasible_fraction > b.feasible_fraction) best = i;
    } else if (length(a) != length(b)) {
      if (length(a) > length(b)) best = i;
    } else if (a.tau_mean_pct != b.tau_mean_pct) {
      if (a.tau_mean_pct < b.tau_mean_pct) best = i;
    } else if (a.qd_mean_pct < b.qd_mean_pct) {
      best = i;
    }
  }
  return best;
}

SeamChecker::SeamChecker(const std::string& urdf_file, const std::string& scene_file, const FileLimits& limits)
    : scene_(std::make_unique<Scene>()) {
  read_scene_file(scene_file, *scene_, setup_, limits);
  try {
    robot_ = std::make_unique<Robot>(Robot::from_urdf_file(urdf_file, setup_.tool));
  } catch (const std::invalid_argument& e) {
    // issue 30: the tool name (from the scene file) and the URDF may hold control
    // characters; an unknown tool is the scene's field (urdf_model.cpp's message).
    const std::string msg = printable(e.what(), 1000);
    if (msg.find("unknown tool frame '") != std::string::npos)
      throw std::invalid_argument(escape_controls(scene_file) + ": robot.tool: " + msg);
    throw std::invalid_argument(msg);
  }
  ik_ = std::make_unique<IkSolver>(*robot_);
  model_ = std::make_unique<RobotCollisionModel>(*robot_);
}

std::vector<PostureTrack> SeamChecker::check(const SeamPath& path) const {
  const EvaluationContext ctx{*robot_, *ik_, scene_.get(), model_.get()};
  try {
    return setup_.free_spin ? evaluate_path_free_spin(ctx, path.poses, path.times, setup_.base, setup_.request)
                            : evaluate_path(ctx, path.poses, path.times, setup_.base, setup_.request);
  } catch (const std::invalid_argument& e) {
    // issue 30: their validation names the argument ("poses[2]"), not the file.
    if (path.file.empty()) throw;
    throw std::invalid_argument(escape_controls(path.file) + ": " + e.what());
  }
}

}  // namespace weldcpp
