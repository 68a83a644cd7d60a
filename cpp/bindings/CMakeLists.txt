# pybind11 module weldcpp._core (design.md: one binding file per area).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG REQUIRED)
pybind11_add_module(_core MODULE module.cpp robot_bindings.cpp ik_bindings.cpp numeric_ik_bindings.cpp
  collision_bindings.cpp
  evaluation_bindings.cpp)
target_link_libraries(_core PRIVATE weldcpp::core)
install(TARGETS _core LIBRARY DESTINATION weldcpp COMPONENT python)
# The bundled robots travel with the package (weldcpp.robots.load).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/urdf/ DESTINATION weldcpp/urdf COMPONENT python
  FILES_MATCHING PATTERN "*.urdf" PATTERN "uncertainty.yaml")
