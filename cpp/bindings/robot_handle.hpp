#pragma once
// The Python-side Robot: the immutable model plus a workspace for single (GIL-held) calls.
// Batch calls make their own RobotData so that they can run with the GIL released.
#include <memory>

#include "weldcpp/ik/ik.hpp"
#include "weldcpp/model/kinematics.hpp"

namespace weldcpp::bindings {

struct RobotHandle {
 public:
  explicit RobotHandle(Robot robot)
      : model(std::make_shared<Robot>(std::move(robot))), data(std::make_unique<RobotData>(*model)) {}
  std::shared_ptr<Robot> model;
  std::unique_ptr<RobotData> data;

  // The IK solver, built on first use: it reads the DH parameters from the joint axes and
  // picks a closed form or the general solver (ik.hpp), and keeps the robot's L_arm of then.
  const IkSolver& ik() {
    if (!ik_solver) ik_solver = std::make_unique<IkSolver>(*model);
    return *ik_solver;
  }

 private:
  std::unique_ptr<IkSolver> ik_solver;
};

}  // namespace weldcpp::bindings
