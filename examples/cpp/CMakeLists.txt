# A controller-side consumer of the installed core: no Python involved.
cmake_minimum_required(VERSION 3.22)
project(weldcpp_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(weldcpp REQUIRED)
add_executable(fk_example main.cpp)
target_link_libraries(fk_example PRIVATE weldcpp::core)
# The controller's seam check from plain files (README "Controller files").
add_executable(check_seam check_seam.cpp)
target_link_libraries(check_seam PRIVATE weldcpp::core)
