find_package(GTest REQUIRED)
include(GoogleTest)

function(weldcpp_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE weldcpp::core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE WELDCPP_URDF_DIR="${PROJECT_SOURCE_DIR}/urdf"
                                             WELDCPP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name})
endfunction()

weldcpp_test(test_kinematics)
weldcpp_test(test_urdf_errors)
# test_no_alloc interposes malloc, which AddressSanitizer owns (scripts/asan.sh): it runs in
# the plain build only.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  weldcpp_test(test_no_alloc)
endif()
weldcpp_test(test_ik)
weldcpp_test(test_ik_general_parts)
weldcpp_test(test_ik_polynomial)
weldcpp_test(test_collision)
weldcpp_test(test_segment_triangle)
target_link_libraries(test_segment_triangle PRIVATE fcl)  # the oracle: FCL capsule-triangle
weldcpp_test(test_collision_coherence)
target_link_libraries(test_collision_coherence PRIVATE fcl)  # shape types of the robot's bodies
weldcpp_test(test_collision_bounds)
target_link_libraries(test_collision_bounds PRIVATE fcl)  # the oracle: FCL's distance
weldcpp_test(test_evaluation)
weldcpp_test(test_joint_limits)
weldcpp_test(test_cuspidal)
weldcpp_test(test_general_arm)
weldcpp_test(test_dynamics)
weldcpp_test(test_hostile_input)
weldcpp_test(test_seam_files)
