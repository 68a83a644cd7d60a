#pragma once
// The Python-side Robot: the immutable model plus a workspace for single (GIL-held) calls.
// Batch calls make their own RobotData so that they can run with the GIL released.
#include <memory>

#include "weldcpp/kinematics.hpp"

namespace weldcpp::bindings {

struct RobotHandle {
  explicit RobotHandle(Robot robot)
      : model(std::make_shared<Robot>(std::move(robot))), data(std::make_unique<RobotData>(*model)) {}
  std::shared_ptr<Robot> model;
  std::unique_ptr<RobotData> data;
};

}  // namespace weldcpp::bindings
