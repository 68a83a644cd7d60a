// Segment and triangle distances, closed form (Ericson, Real-Time Collision Detection).
#include "collision/segment_triangle.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace weldcpp {
namespace {

double clamp01(double t) { return std::min(1.0, std::max(0.0, t)); }

Eigen::Vector3d closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? clamp01((p - a).dot(ab) / len2) : 0.0;
  return a + t * ab;
}

// A triangle whose normal is this small relative to its edges has no interior worth the
// name: its edges are the whole of it.
bool degenerate(const Eigen::Vector3d& n, const Eigen::Vector3d& ab, const Eigen::Vector3d& ac) {
  return n.squaredNorm() <= 1e-24 * ab.squaredNorm() * ac.squaredNorm();
}

}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  if (degenerate(ab.cross(ac), ab, ac)) {
    Eigen::Vector3d best = closest_on_segment(p, a, b);
    for (const Eigen::Vector3d& q : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  // Ericson 5.1.5: the Voronoi region of p, vertex, edge or face.
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double point_triangle_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c) {
  return (closest_point_on_triangle(p, a, b, c) - p).squaredNorm();
}

void closest_points_segment_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                    const Eigen::Vector3d& q1, Eigen::Vector3d& on_p, Eigen::Vector3d& on_q) {
  // Ericson 5.1.9, with his guards for point-like segments.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-30;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    on_p = p0;
    on_q = q0;
    return;
  }
  if (a <= kTiny) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  on_p = p0 + d1 * s;
  on_q = q0 + d2 * t;
}

double segment_segment_distance2(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                 const Eigen::Vector3d& q1) {
  Eigen::Vector3d on_p, on_q;
  closest_points_segment_segment(p0, p1, q0, q1, on_p, on_q);
  return (on_p - on_q).squaredNorm();
}

double segment_triangle_distance2(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double d2 = std::min({segment_segment_distance2(p0, p1, a, b), segment_segment_distance2(p0, p1, b, c),
                        segment_segment_distance2(p0, p1, c, a)});
  const Eigen::Vector3d ab = b - a, ac = c - a, n = ab.cross(ac);
  if (degenerate(n, ab, ac)) return d2;
  d2 = std::min({d2, point_triangle_distance2(p0, a, b, c), point_triangle_distance2(p1, a, b, c)});
  // Does the segment cross the triangle? Its endpoints on either side of the plane, and the
  // crossing point inside (barycentric signs relative to the normal).
  const double s0 = n.dot(p0 - a), s1 = n.dot(p1 - a);
  if ((s0 > 0.0 && s1 > 0.0) || (s0 < 0.0 && s1 < 0.0) || s0 == s1) return d2;
  const Eigen::Vector3d x = p0 + (s0 / (s0 - s1)) * (p1 - p0);
  const bool inside = n.dot(ab.cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 &&
                      n.dot((a - c).cross(x - c)) >= 0.0;
  return inside ? 0.0 : d2;
}

bool triangle_meets_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             const Eigen::Vector3d& e0, const Eigen::Vector3d& e1, double radius) {
  const Eigen::Vector3d axis = e1 - e0;
  const double length2 = axis.squaredNorm();
  if (!(length2 > 0.0)) return segment_triangle_distance2(e0, e0, a, b, c) <= 0.0;  // a flat disc of no area
  // Sutherland-Hodgman against 0 <= t <= length2, t = axis . (x - e0): a triangle cut by two
  // parallel planes keeps at most 5 vertices.
  Eigen::Vector3d poly[8], next[8];
  int n = 3;
  poly[0] = a, poly[1] = b, poly[2] = c;
  for (const double side : {1.0, -1.0}) {
    // Keep side * (t - limit) <= 0: the far plane, then the near one.
    const double limit = side > 0 ? length2 : 0.0;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d &p = poly[i], &q = poly[(i + 1) % n];
      const double fp = side * (axis.dot(p - e0) - limit), fq = side * (axis.dot(q - e0) - limit);
      if (fp <= 0.0) next[m++] = p;
      if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) next[m++] = p + (fp / (fp - fq)) * (q - p);
    }
    n = m;
    for (int i = 0; i < n; ++i) poly[i] = next[i];
    if (n == 0) return false;
  }
  const double r2 = radius * radius;
  if (n < 3) return segment_segment_distance2(e0, e1, poly[0], poly[n - 1]) <= r2;
  for (int i = 1; i + 1 < n; ++i)
    if (segment_triangle_distance2(e0, e1, poly[0], poly[i], poly[i + 1]) <= r2) return true;
  return false;
}

}  // namespace weldcpp
