#pragma once
// Closed-form distances between a segment and a triangle (Ericson, Real-Time Collision
// Detection, 5.1.5 and 5.1.9), the exact leaf test of the capsule bound in
// collision_bounds.cpp. No allocation, no iteration: unlike libccd's GJK, which FCL
// 0.7 runs per triangle with a heap-allocated triangle object.
#include <Eigen/Core>

namespace weldcpp {

// The point of triangle abc nearest to p (degenerate triangles included).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c);

// Squared distance from point p to triangle abc (degenerate triangles included).
double point_triangle_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c);

// The closest points of segments p0p1 and q0q1 (either may be a point): on_p, on_q.
void closest_points_segment_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                    const Eigen::Vector3d& q1, Eigen::Vector3d& on_p, Eigen::Vector3d& on_q);

// Squared distance between segments p0p1 and q0q1 (either may be a point).
double segment_segment_distance2(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                 const Eigen::Vector3d& q1);

// Squared distance between segment p0p1 (possibly a point) and triangle abc: 0 when they
// cross, else the least of the endpoint-to-triangle and segment-to-edge distances (the
// closest pair of two convex sets that do not meet has one point on a boundary).
double segment_triangle_distance2(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Does triangle abc meet the solid cylinder whose axis is the segment e0e1 (its end discs
// through e0 and e1) and whose radius is `radius`? Exact: the triangle clipped to the slab
// between the end planes, a convex polygon, meets the cylinder iff it comes within
// `radius` of the axis (every point of the clipped polygon projects onto the axis segment).
bool triangle_meets_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             const Eigen::Vector3d& e0, const Eigen::Vector3d& e1, double radius);

}  // namespace weldcpp
