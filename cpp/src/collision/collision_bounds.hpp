#pragma once
// Cheap, exact proofs that settle most pairs of the margin check before FCL's queries
// (issue 11: near a dense mesh FCL 0.7 runs libccd's GJK per triangle, with a heap
// allocation each). Each robot primitive has two capsules on a principal axis: an outer one
// that holds it and an inner one that it holds. If the outer capsule is farther than the
// margin from the other body, so is the primitive; if the inner capsule is closer, so is
// the primitive. Distances are closed form: segment-triangle at the leaves of the mesh's
// own BVH (FCL's OBBRSS tree), segment-segment between capsules, a segment's box against a
// box. Where capsules are too loose (a cylinder's rim, a box's corners, two cylinders end
// to end), separating axes bound the distance from below and alternating projections
// between the two convex sets (primitive and primitive, or primitive and triangle) bound
// it from above. What cannot be proven either way goes to FCL, unchanged.
#include "weldcpp/collision/collision.hpp"

namespace weldcpp {

enum class Bound {
  kClear,     // every point of the primitive is at least clear_at from the other body
  kTouching,  // some point of it is closer than touch_below (a point of its inner capsule)
  kUnknown,   // neither proven: ask FCL
};

// The primitive `prim` (sphere, box or cylinder) at pose_prim against `other` (a mesh, box,
// sphere or cylinder) at pose_other. Touching is looked for only when touch_below > 0. Other
// shapes, and mesh trees deeper than the traversal's stack, give kUnknown. With kClear,
// `lower` (when given) is set to a proven lower bound of the distance, >= clear_at: what the
// proof showed (CollisionData::memo keeps it for the next queries). With kTouching, `upper`
// (when given) is set to u <= touch_below such that the two bodies are at most max(0, u)
// apart, and stay closer than touch_below while they move by less than touch_below - u: u
// is the distance from a point of the primitive's inner capsule to the other body less that
// capsule's radius (a ball the primitive holds), or touch_below where the proof gave no
// such point (CollisionData::Witness keeps it).
Bound capsule_bound(const CollisionShape& prim, const Pose& pose_prim, const CollisionShape& other,
                    const Pose& pose_other, double clear_at, double touch_below, double* lower = nullptr,
                    double* upper = nullptr);

}  // namespace weldcpp
