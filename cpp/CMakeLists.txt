# The core library weldcpp::core: everything a controller embeds, no Python.
include(GNUInstallDirs)
add_library(weldcpp_core
  src/urdf_model.cpp
  src/xml_depth.cpp
  src/robot.cpp
  src/kinematics.cpp
  src/dynamics.cpp
  src/dh.cpp
  src/ik.cpp
  src/ik_spherical_wrist.cpp
  src/ik_parallel_axes.cpp
  src/ik_general.cpp
  src/ik_position_3r.cpp
  src/ik_search_1d.cpp
  src/ik_search_2d.cpp
  src/ik_newton.cpp
  src/singularity.cpp
  src/collision_mesh.cpp
  src/collision_shape.cpp
  src/collision_scene.cpp
  src/collision_robot.cpp
  src/collision_allowed.cpp
  src/collision_check.cpp
  src/collision_bounds.cpp
  src/segment_triangle.cpp
  src/evaluation.cpp
  src/evaluation_free_spin.cpp
  src/seam_check.cpp
  src/seam_files.cpp
  src/path_files.cpp
  src/strict_json.cpp
  src/strict_csv.cpp
  src/printable.cpp
  src/validate.cpp
)
add_library(weldcpp::core ALIAS weldcpp_core)
set_target_properties(weldcpp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME weldcpp_core)
target_include_directories(weldcpp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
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
