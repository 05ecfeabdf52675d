find_package(GTest REQUIRED)

# One gtest main for every test binary: seeds the project's PRNG per test.
add_library(handeye_test_main STATIC test_main.cc test_util.h)
target_link_libraries(handeye_test_main PUBLIC GTest::gtest GTest::gmock
                      handeye::core glog::glog)
target_include_directories(handeye_test_main PUBLIC ${PROJECT_SOURCE_DIR})

include(GoogleTest)
# handeye_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(handeye_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE handeye_test_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    HANDEYE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

handeye_add_test(core_rotation_test SOURCES core/rotation_test.cc)
handeye_add_test(core_dual_quaternion_test SOURCES core/dual_quaternion_test.cc)
# [kinematics tests]
handeye_add_test(core_kinematics_test SOURCES core/kinematics_test.cc LIBS Ceres::ceres)
# [closed-form tests]
handeye_add_test(core_target_symmetry_test SOURCES core/target_symmetry_test.cc)
handeye_add_test(core_closed_form_test SOURCES core/closed_form_test.cc LIBS yaml-cpp)
# [camera / target / scene tests]
handeye_add_test(core_camera_test SOURCES core/camera_test.cc)
handeye_add_test(core_synthetic_scene_test SOURCES core/synthetic_scene_test.cc)
# [refine tests]
if(TARGET handeye_refine)
  handeye_add_test(refine_rotation_manifold_test
    SOURCES refine/rotation_manifold_test.cc LIBS handeye::refine)
  handeye_add_test(refine_cost_functions_test
    SOURCES refine/cost_functions_test.cc LIBS handeye::refine)
  handeye_add_test(refine_identifiability_test
    SOURCES refine/identifiability_test.cc LIBS handeye::refine)
  handeye_add_test(refine_refinement_test
    SOURCES refine/refinement_test.cc LIBS handeye::refine)
  handeye_add_test(refine_covariance_test
    SOURCES refine/covariance_test.cc LIBS handeye::refine)
  handeye_add_test(refine_crlb_test
    SOURCES refine/crlb_test.cc LIBS handeye::refine)
  handeye_add_test(refine_dh_refinement_test
    SOURCES refine/dh_refinement_test.cc LIBS handeye::refine)
  handeye_add_test(refine_joint_noise_test
    SOURCES refine/joint_noise_test.cc LIBS handeye::refine)
  handeye_add_test(refine_efficiency_test
    SOURCES refine/efficiency_test.cc LIBS handeye::refine)
endif()

# find_package(handeye) from a downstream project against the installed tree.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 300)

# The handeye command, run as a user runs it.
if(TARGET handeye)
  handeye_add_test(tools_handeye_cli_test SOURCES tools/handeye_cli_test.cc)
  target_compile_definitions(tools_handeye_cli_test PRIVATE
    HANDEYE_BINARY="$<TARGET_FILE:handeye>")
  add_dependencies(tools_handeye_cli_test handeye)
endif()

# handeye bench in tiny configurations.
if(TARGET handeye)
  handeye_add_test(tools_bench_cli_test SOURCES tools/bench_cli_test.cc
                   LIBS yaml-cpp)
  target_compile_definitions(tools_bench_cli_test PRIVATE
    HANDEYE_BINARY="$<TARGET_FILE:handeye>")
  add_dependencies(tools_bench_cli_test handeye)
endif()

# [detection tests]
if(TARGET handeye_io)
  handeye_add_test(io_render_test SOURCES io/render_test.cc LIBS handeye::io)
  handeye_add_test(io_detect_test SOURCES io/detect_test.cc LIBS handeye::io)
  handeye_add_test(io_pnp_test SOURCES io/pnp_test.cc LIBS handeye::io)
  handeye_add_test(io_charuco_test SOURCES io/charuco_test.cc LIBS handeye::io)
  handeye_add_test(io_marker_test SOURCES io/marker_test.cc LIBS handeye::io)
  handeye_add_test(io_modified_circle_grid_test
    SOURCES io/modified_circle_grid_test.cc LIBS handeye::io)
  handeye_add_test(io_intrinsics_test SOURCES io/intrinsics_test.cc LIBS handeye::io)
endif()
if(TARGET handeye)
  handeye_add_test(tools_detect_cli_test SOURCES tools/detect_cli_test.cc
    LIBS handeye::io)
  target_compile_definitions(tools_detect_cli_test PRIVATE
    HANDEYE_BINARY="$<TARGET_FILE:handeye>")
  add_dependencies(tools_detect_cli_test handeye)
endif()

# [importer tests]
if(TARGET handeye_io)
  handeye_add_test(io_importers_test SOURCES io/importers_test.cc LIBS handeye::io)
endif()

# [io tests]
if(TARGET handeye_io)
  handeye_add_test(io_dataset_io_test SOURCES io/dataset_io_test.cc LIBS handeye::io)
  handeye_add_test(io_result_io_test SOURCES io/result_io_test.cc LIBS handeye::io)
  handeye_add_test(io_atomic_file_test SOURCES io/atomic_file_test.cc LIBS handeye::io)
  handeye_add_test(io_sha256_test SOURCES io/sha256_test.cc LIBS handeye::io)
endif()

# [report html tests]
if(TARGET handeye_io)
  handeye_add_test(io_report_html_test SOURCES io/report_html_test.cc LIBS handeye::io)
  target_compile_definitions(io_report_html_test PRIVATE
    HANDEYE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# [report data and QA report tests]
if(TARGET handeye_io)
  handeye_add_test(io_report_data_io_test SOURCES io/report_data_io_test.cc
                   LIBS handeye::io)
endif()
if(TARGET handeye)
  handeye_add_test(tools_calibrate_e2e_test SOURCES tools/calibrate_e2e_test.cc
                   LIBS handeye::io)
  handeye_add_test(tools_report_cli_test SOURCES tools/report_cli_test.cc)
  foreach(test tools_calibrate_e2e_test tools_report_cli_test)
    target_compile_definitions(${test} PRIVATE
      HANDEYE_BINARY="$<TARGET_FILE:handeye>")
    add_dependencies(${test} handeye)
  endforeach()
endif()
