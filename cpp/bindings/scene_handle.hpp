#pragma once
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "robot_handle.hpp"
#include "weldcpp/collision.hpp"

namespace weldcpp::bindings {

// The Python Scene: the environment plus each robot's collision model, built on the first
// check with that robot and kept (robot meshes are loaded once).
struct SceneHandle {
  Scene scene;
  // FCL 0.7 gives wrong verdicts when two threads query the same geometry objects at once
  // (weldcpp/evaluation.hpp, EvaluationRequest::threads): calls that release the GIL hold
  // this, so Python threads sharing a Scene take turns.
  std::mutex queries;
  std::vector<std::pair<std::shared_ptr<Robot>, std::shared_ptr<const RobotCollisionModel>>> models;

  const RobotCollisionModel& model_for(const std::shared_ptr<Robot>& robot) {
    for (const auto& [r, m] : models)
      if (r == robot) return *m;
    models.emplace_back(robot, std::make_shared<const RobotCollisionModel>(*robot));
    return *models.back().second;
  }
};

}  // namespace weldcpp::bindings
