// Usage: fk_example ROBOT.urdf q1 q2 q3 q4 q5 q6
// Prints the weld-tip pose in the base frame (4 rows) and the floor-mounted holding
// torques (1 row), with full precision.
#include <weldcpp/model/dynamics.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: %s ROBOT.urdf q1 q2 q3 q4 q5 q6\n", argv[0]);
    return 2;
  }
  try {
    const weldcpp::Robot robot = weldcpp::Robot::from_urdf_file(argv[1]);
    weldcpp::RobotData data(robot);
    weldcpp::Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = std::strtod(argv[2 + i], nullptr);
    const Eigen::Matrix4d T = weldcpp::fk(robot, data, q).matrix();
    for (int r = 0; r < 4; ++r)
      std::printf("%.17g %.17g %.17g %.17g\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
    const weldcpp::Vector6d tau = weldcpp::gravity_torques(robot, data, q, weldcpp::Pose::Identity());
    for (int i = 0; i < 6; ++i) std::printf("%.17g%c", tau[i], i < 5 ? ' ' : '\n');
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
