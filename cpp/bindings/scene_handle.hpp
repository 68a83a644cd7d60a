#pragma once
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "abandonable.hpp"
#include "robot_handle.hpp"
#include "weldcpp/collision/collision.hpp"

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
//
// Loading a mesh (add_mesh, and a robot's meshes on its first check) runs with the GIL
// released and can be given up on by Ctrl-C (abandonable.hpp; issue 16, audit gap 6). The
// scene is not touched until the mesh is loaded and its hierarchy built: other threads may
// check it meanwhile; the object is added, with the GIL held, only if no check runs then.
struct SceneHandle {
  Scene scene;
  std::vector<std::pair<std::shared_ptr<Robot>, std::shared_ptr<const RobotCollisionModel>>> models;
  std::atomic<int> running{0};

  // Call with the GIL held. The model is built with it released.
  const RobotCollisionModel& model_for(const std::shared_ptr<Robot>& robot) {
    for (const auto& [r, m] : models)
      if (r == robot) return *m;
    auto built = run_abandonable<std::shared_ptr<const RobotCollisionModel>>(
        [robot] { return std::make_shared<const RobotCollisionModel>(*robot); });
    for (const auto& [r, m] : models)  // another thread built it meanwhile
      if (r == robot) return *m;
    models.emplace_back(robot, std::move(built));
    return *models.back().second;
  }

  // Scene::add_mesh, the load and the hierarchy built with the GIL released. Meshes of the
  // same file and scale share one hierarchy, as Scene::add_mesh does (its cache is private).
  void add_mesh(const std::string& name, const std::string& path, const Pose& pose, const Eigen::Vector3d& scale,
                bool workpiece) {
    const CollisionShape* cached = nullptr;
    for (const auto& c : meshes)
      if (c.path == path && c.scale == scale) cached = &c.shape;
    if (cached) {
      scene.add(name, *cached, pose, workpiece);
      return;
    }
    CollisionShape shape = run_abandonable<CollisionShape>([path, scale] {
      return CollisionShape::mesh(std::make_shared<const TriangleMesh>(load_mesh(path, scale)));
    });
    require_idle("Scene.add_mesh");  // a check may have started while the GIL was released
    scene.add(name, shape, pose, workpiece);
    meshes.push_back({path, scale, std::move(shape)});
  }

  // Throws (RuntimeError) while a check runs; `call` names the refused call.
  void require_idle(const char* call) const {
    if (running.load() > 0)
      throw std::runtime_error(std::string(call) +
                               ": the scene is being checked in another thread (Scene.check, Scene.check_batch or "
                               "evaluate_path); a Scene is immutable while a check runs: add every object first");
  }

 private:
  struct LoadedMesh {
    std::string path;
    Eigen::Vector3d scale;
    CollisionShape shape;
  };
  std::vector<LoadedMesh> meshes;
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
