#pragma once
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "robot_handle.hpp"
#include "weldcpp/collision.hpp"

namespace weldcpp::bindings {

// The Python Scene: the environment plus each robot's collision model, built on the first
// check with that robot and kept (robot meshes are loaded once).
//
// issue 16: a Scene is immutable while a check runs. Checks (Scene.check, check_batch,
// evaluate_path) read the objects with the GIL released; an add_* from another Python
// thread would reallocate them under the check (a use-after-free). Checks count
// themselves in `running` while they hold the GIL, and add_* (which holds the GIL
// throughout) refuses with an error naming the call while the count is not zero. An error
// rather than a lock: a lock would make add_* wait, holding the GIL, for a check that may
// need the GIL to poll Ctrl-C.
struct SceneHandle {
  Scene scene;
  std::vector<std::pair<std::shared_ptr<Robot>, std::shared_ptr<const RobotCollisionModel>>> models;
  std::atomic<int> running{0};

  const RobotCollisionModel& model_for(const std::shared_ptr<Robot>& robot) {
    for (const auto& [r, m] : models)
      if (r == robot) return *m;
    models.emplace_back(robot, std::make_shared<const RobotCollisionModel>(*robot));
    return *models.back().second;
  }

  // Throws (RuntimeError) while a check runs; `call` names the refused call.
  void require_idle(const char* call) const {
    if (running.load() > 0)
      throw std::runtime_error(std::string(call) +
                               ": the scene is being checked in another thread (Scene.check, Scene.check_batch or "
                               "evaluate_path); a Scene is immutable while a check runs: add every object first");
  }
};

// Marks a scene in use for a check's lifetime (null: no scene). Construct with the GIL held.
class SceneInUse {
 public:
  explicit SceneInUse(SceneHandle* s) : s_(s) {
    if (s_) ++s_->running;
  }
  ~SceneInUse() {
    if (s_) --s_->running;
  }
  SceneInUse(const SceneInUse&) = delete;
  SceneInUse& operator=(const SceneInUse&) = delete;

 private:
  SceneHandle* s_;
};

}  // namespace weldcpp::bindings
