#include "weldcpp/model/robot.hpp"

#include <cmath>
#include <stdexcept>

namespace weldcpp {

void Robot::set_l_arm(double l_arm) {
  if (!(l_arm > 0.0) || !std::isfinite(l_arm))
    throw std::invalid_argument("l_arm: expected a positive length in metres, got " + std::to_string(l_arm));
  l_arm_ = l_arm;
}

int Robot::link_index(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace weldcpp
