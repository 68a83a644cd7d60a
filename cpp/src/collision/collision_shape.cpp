// CollisionShape: FCL primitives and OBBRSS meshes, their world boxes, and the inside test
// for closed meshes (FCL's BVH meshes are hollow, design.md).
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/geometry/shape/utility.h>
#include <fcl/math/bv/OBBRSS.h>

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "weldcpp/collision/collision.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {
namespace {

// issue 16: also at most kMaxLength, so that FCL never computes with an overflowing size.
void require_positive(double v, const char* what) { require_length(v, what); }

template <class Shape>
Eigen::AlignedBox3d fcl_aabb(const fcl::CollisionGeometry<double>& g, const Pose& pose) {
  fcl::AABBd bv;
  fcl::computeBV(static_cast<const Shape&>(g), pose, bv);
  return Eigen::AlignedBox3d(bv.min_, bv.max_);
}

}  // namespace

CollisionShape CollisionShape::box(const Eigen::Vector3d& size) {
  for (int i = 0; i < 3; ++i) require_positive(size[i], "box size");
  CollisionShape s;
  auto g = std::make_shared<fcl::Boxd>(size);
  g->computeLocalAABB();
  s.geometry_ = g;
  return s;
}

CollisionShape CollisionShape::cylinder(double radius, double length) {
  require_positive(radius, "cylinder radius");
  require_positive(length, "cylinder length");
  CollisionShape s;
  auto g = std::make_shared<fcl::Cylinderd>(radius, length);  // FCL and URDF: along z, centred
  g->computeLocalAABB();
  s.geometry_ = g;
  return s;
}

CollisionShape CollisionShape::sphere(double radius) {
  require_positive(radius, "sphere radius");
  CollisionShape s;
  auto g = std::make_shared<fcl::Sphered>(radius);
  g->computeLocalAABB();
  s.geometry_ = g;
  return s;
}

CollisionShape CollisionShape::mesh(std::shared_ptr<const TriangleMesh> mesh) {
  if (!mesh || mesh->triangles.empty()) throw std::invalid_argument("mesh: no triangles (empty mesh)");
  const int n = static_cast<int>(mesh->vertices.size());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh->triangles.size());
  for (const auto& t : mesh->triangles) {
    assert(t.minCoeff() >= 0 && t.maxCoeff() < n);
    tris.emplace_back(t[0], t[1], t[2]);
  }
  (void)n;
  // OBBRSS: FCL queries a moved OBBRSS mesh in place (an AABB mesh is copied and
  // transformed on every query), and RSS bounds make distance pruning tight.
  auto g = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  g->beginModel(static_cast<int>(tris.size()), n);
  g->addSubModel(mesh->vertices, tris);
  g->endModel();
  g->computeLocalAABB();
  CollisionShape s;
  s.geometry_ = g;
  s.mesh_ = std::move(mesh);
  return s;
}

Eigen::AlignedBox3d CollisionShape::world_aabb(const Pose& pose) const {
  switch (geometry_->getNodeType()) {
    case fcl::GEOM_BOX: return fcl_aabb<fcl::Boxd>(*geometry_, pose);
    case fcl::GEOM_CYLINDER: return fcl_aabb<fcl::Cylinderd>(*geometry_, pose);
    case fcl::GEOM_SPHERE: return fcl_aabb<fcl::Sphered>(*geometry_, pose);
    default: break;
  }
  // A mesh: the box around its local box's corners (8 points, not every vertex).
  const auto& local = geometry_->aabb_local;
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? local.max_[0] : local.min_[0], (c & 2) ? local.max_[1] : local.min_[1],
                                 (c & 4) ? local.max_[2] : local.min_[2]);
    out.extend(pose * corner);
  }
  return out;
}

Eigen::Vector3d CollisionShape::interior_point() const {
  // Primitives are centred on their frame; a mesh's first vertex lies on the body.
  return mesh_ ? mesh_->vertices[mesh_->triangles.front()[0]] : Eigen::Vector3d::Zero();
}

bool CollisionShape::contains(const Eigen::Vector3d& p) const {
  if (!closed()) return false;
  // Generalised winding number (sum of the solid angles of the triangles seen from p,
  // Van Oosterom & Strackee): +-1 inside a closed surface, 0 outside, whatever the
  // orientation of the triangles as long as it is consistent.
  double w = 0.0;
  const auto& V = mesh_->vertices;
  for (const auto& t : mesh_->triangles) {
    const Eigen::Vector3d a = V[t[0]] - p, b = V[t[1]] - p, c = V[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    w += 2.0 * std::atan2(num, den);
  }
  return std::abs(w) > 2.0 * M_PI;  // |w| / 4 pi > 1/2
}

}  // namespace weldcpp
