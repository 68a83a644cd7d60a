#pragma once
// An independent oracle for the tests: the spec's standard-DH tables (spec/robots.md),
// written here again, and their product Rz(q) Tz(d) Tx(a) Rx(alpha) with plain Eigen.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>

namespace oracle {

struct Row {
  double d, a, alpha;
};

inline std::array<Row, 6> dh_table(const std::string& robot) {
  const double h = M_PI / 2;
  if (robot == "puma_like") return {{{0.11, 0, h}, {0, 0.42, 0}, {0, 0, -h}, {0.38, 0, h}, {0, 0, -h}, {0, 0, 0}}};
  return {{{0.117, 0, h}, {0, 0.38, 0}, {0, 0.355, 0}, {-0.11, 0, h}, {0.22, 0, -h}, {0.19, 0, 0}}};
}

inline Eigen::Matrix4d dh(double q, const Row& r) {
  const double cq = std::cos(q), sq = std::sin(q), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
  Eigen::Matrix4d T;
  T << cq, -sq * ca, sq * sa, r.a * cq, sq, cq * ca, -cq * sa, r.a * sq, 0, sa, ca, r.d, 0, 0, 0, 1;
  return T;
}

// Frame k (0..6) of the DH chain at q.
inline Eigen::Matrix4d frame(const std::string& robot, const double* q, int k) {
  const auto t = dh_table(robot);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < k; ++i) T = T * dh(q[i], t[i]);
  return T;
}

// spec/robots.md "Torch": contact tip in the flange frame, wire = Ry(45 deg) of flange z,
// weld tip 0.015 m further along the wire.
inline Eigen::Matrix4d flange_to_weld_tip(const std::string& robot) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.topRightCorner<3, 1>() = robot == "puma_like" ? Eigen::Vector3d(0.03, 0, 0.37) : Eigen::Vector3d(0.04, 0, 0);
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(2, 3) = 0.015;
  return T * S;
}

}  // namespace oracle
