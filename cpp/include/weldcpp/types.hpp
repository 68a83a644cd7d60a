#pragma once
// Common fixed-size types of the weldcpp core (design.md: Eigen at the API boundary).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace weldcpp {

constexpr int kDof = 6;  // spec/robots.md: both morphologies are 6R arms.

using Vector6d = Eigen::Matrix<double, kDof, 1>;
using Matrix6d = Eigen::Matrix<double, 6, kDof>;
using Pose = Eigen::Isometry3d;

}  // namespace weldcpp
