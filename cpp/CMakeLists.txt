# The core library weldcpp::core: everything a controller embeds, no Python.
include(GNUInstallDirs)
# One list per area (cpp/src/<area>, public headers in include/weldcpp/<area>).
# model/: the robot: URDF, kinematics, dynamics, DH parameters.
set(WELDCPP_MODEL_SOURCES
  src/model/urdf_model.cpp
  src/model/xml_depth.cpp
  src/model/robot.cpp
  src/model/kinematics.cpp
  src/model/dynamics.cpp
  src/model/dh.cpp
)
# ik/: inverse kinematics: the closed forms, the general solver, singularity distances.
set(WELDCPP_IK_SOURCES
  src/ik/ik.cpp
  src/ik/ik_spherical_wrist.cpp
  src/ik/ik_parallel_axes.cpp
  src/ik/ik_general.cpp
  src/ik/ik_position_3r.cpp
  src/ik/ik_search_1d.cpp
  src/ik/ik_search_2d.cpp
  src/ik/ik_polynomial.cpp
  src/ik/ik_newton.cpp
  src/ik/singularity.cpp
)
# collision/: the scene, the robot's bodies, the margin check and its bounds.
set(WELDCPP_COLLISION_SOURCES
  src/collision/collision_mesh.cpp
  src/collision/collision_shape.cpp
  src/collision/collision_scene.cpp
  src/collision/collision_robot.cpp
  src/collision/collision_allowed.cpp
  src/collision/collision_check.cpp
  src/collision/collision_bounds.cpp
  src/collision/segment_triangle.cpp
)
# evaluation/: a path's rules, the free spin, the controller's seam check.
set(WELDCPP_EVALUATION_SOURCES
  src/evaluation/evaluation.cpp
  src/evaluation/evaluation_free_spin.cpp
  src/evaluation/seam_check.cpp
)
# io/: the controller's files (scene JSON, path CSV), the validation layer.
set(WELDCPP_IO_SOURCES
  src/io/seam_files.cpp
  src/io/path_files.cpp
  src/io/strict_json.cpp
  src/io/strict_csv.cpp
  src/io/printable.cpp
  src/io/validate.cpp
)
add_library(weldcpp_core
  ${WELDCPP_MODEL_SOURCES}
  ${WELDCPP_IK_SOURCES}
  ${WELDCPP_COLLISION_SOURCES}
  ${WELDCPP_EVALUATION_SOURCES}
  ${WELDCPP_IO_SOURCES}
)
add_library(weldcpp::core ALIAS weldcpp_core)
set_target_properties(weldcpp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME weldcpp_core)
target_include_directories(weldcpp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The private headers by area ("ik/ik_general.hpp"), for the sources only: never installed.
target_include_directories(weldcpp_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# KDL has no imported target (design.md): its include dirs and library name.
target_include_directories(weldcpp_core SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(weldcpp_core
  PUBLIC Eigen3::Eigen ${orocos_kdl_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model ${console_bridge_LIBRARIES} fcl assimp::assimp nlohmann_json::nlohmann_json)
target_include_directories(weldcpp_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(weldcpp_core PRIVATE -Wall -Wextra)

include(CMakePackageConfigHelpers)
set(WELDCPP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/weldcpp)
# Component "dev": headers, static library and CMake package; kept out of the Python wheel.
install(TARGETS weldcpp_core EXPORT weldcppTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/weldcpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT weldcppTargets NAMESPACE weldcpp:: DESTINATION ${WELDCPP_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/weldcppConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/weldcppConfig.cmake INSTALL_DESTINATION ${WELDCPP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/weldcppConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/weldcppConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/weldcppConfigVersion.cmake
  DESTINATION ${WELDCPP_CMAKE_DIR} COMPONENT dev)
