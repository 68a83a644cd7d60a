cmake_minimum_required(VERSION 3.22)
project(weldcpp VERSION 0.1.0 LANGUAGES CXX)

# design.md: C++17 core on Eigen, KDL, FCL, urdfdom, assimp (Debian 12 packages).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# design.md: never -march=native (it changes Eigen's alignment, so the ABI of Debian's FCL).

# scikit-build-core defines SKBUILD=2, which option() would read as OFF: test DEFINED.
if(DEFINED SKBUILD)
  set(_weldcpp_default_python ON)
  set(_weldcpp_default_tests OFF)
else()
  set(_weldcpp_default_python OFF)
  set(_weldcpp_default_tests ON)
endif()
option(WELDCPP_BUILD_PYTHON "Build the pybind11 module weldcpp._core" ${_weldcpp_default_python})
option(WELDCPP_BUILD_TESTS "Build the GoogleTest suite (ctest)" ${_weldcpp_default_tests})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)   # no version file: ask for none (design.md)
find_package(fcl 0.7 REQUIRED)   # target fcl (design.md)
find_package(assimp REQUIRED)    # target assimp::assimp
find_package(nlohmann_json 3 REQUIRED)   # the controller scene file (Debian nlohmann-json3-dev)

add_subdirectory(cpp)

if(WELDCPP_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
endif()

if(WELDCPP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(cpp/tests)
endif()
