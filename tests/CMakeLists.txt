find_package(GTest REQUIRED)

# The test targets are not built position-independent (the project's
# default), so that the static main and the executables agree on -fPIC /
# -fPIE and can share the precompiled header.
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)

# One gtest main for every test binary: seeds the project's PRNG per test.
add_library(handeye_test_main STATIC test_main.cc test_util.h)
target_link_libraries(handeye_test_main PUBLIC GTest::gtest GTest::gmock
                      handeye::core glog::glog)
target_include_directories(handeye_test_main PUBLIC ${PROJECT_SOURCE_DIR})
# Build time: the test code itself is compiled at -O1 (the libraries it
# tests keep the build type's optimisation), and every test binary reuses
# one precompiled header of the heavy third-party headers most tests
# include. -Winvalid-pch makes a rejected header visible in the build log.
set(HANDEYE_TEST_COMPILE_OPTIONS $<$<CONFIG:Release>:-O1> -Winvalid-pch)
target_compile_options(handeye_test_main PRIVATE
                       ${HANDEYE_TEST_COMPILE_OPTIONS})
target_precompile_headers(handeye_test_main PRIVATE
  <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense> <Eigen/Geometry>
  <algorithm> <cmath> <string> <vector>)

include(GoogleTest)
# handeye_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(handeye_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE handeye_test_main ${ARG_LIBS})
  target_compile_options(${name} PRIVATE ${HANDEYE_TEST_COMPILE_OPTIONS})
  target_precompile_headers(${name} REUSE_FROM handeye_test_main)
  target_compile_definitions(${name} PRIVATE
    HANDEYE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

# tests/: the helpers' own arithmetic.
handeye_add_test(stat_windows_test SOURCES stat_windows_test.cc)

# core/
handeye_add_test(core_rotation_test SOURCES core/rotation_test.cc LIBS Ceres::ceres)
handeye_add_test(core_dual_quaternion_test SOURCES core/dual_quaternion_test.cc)
handeye_add_test(core_kinematics_test SOURCES core/kinematics_test.cc LIBS Ceres::ceres)
handeye_add_test(core_kinematic_chain_test SOURCES core/kinematic_chain_test.cc)
handeye_add_test(core_urdf_chain_fk_test SOURCES core/urdf_chain_fk_test.cc)
handeye_add_test(core_target_symmetry_test SOURCES core/target_symmetry_test.cc)
handeye_add_test(core_closed_form_test SOURCES core/closed_form_test.cc)
handeye_add_test(core_closed_form_reference_test
                 SOURCES core/closed_form_reference_test.cc LIBS yaml-cpp)
handeye_add_test(core_closed_form_refusal_test
                 SOURCES core/closed_form_refusal_test.cc)
handeye_add_test(core_decision_closed_form_test
                 SOURCES core/decision_closed_form_test.cc)
handeye_add_test(core_camera_test SOURCES core/camera_test.cc)
handeye_add_test(core_camera_models_test SOURCES core/camera_models_test.cc
                 LIBS Ceres::ceres)
handeye_add_test(core_statistics_test SOURCES core/statistics_test.cc)
handeye_add_test(core_chi_square_test SOURCES core/chi_square_test.cc)
handeye_add_test(core_sim_synthetic_scene_test SOURCES core/sim/synthetic_scene_test.cc)
handeye_add_test(core_sim_scene_noise_test SOURCES core/sim/scene_noise_test.cc)
handeye_add_test(core_sim_scara_scene_test SOURCES core/sim/scara_scene_test.cc)
handeye_add_test(core_sim_rig_scene_test SOURCES core/sim/rig_scene_test.cc)
handeye_add_test(core_closed_form_one_axis_test
                 SOURCES core/closed_form_one_axis_test.cc)
handeye_add_test(core_axyb_mapping_test SOURCES core/axyb_mapping_test.cc)
handeye_add_test(core_diagnosis_test SOURCES core/diagnosis_test.cc)
handeye_add_test(core_closed_form_accuracy_test
                 SOURCES core/closed_form_accuracy_test.cc)
# Li and Shah against OpenCV's calibrateRobotWorldHandEye (the test alone
# links OpenCV; core does not).
handeye_add_test(core_closed_form_opencv_test
                 SOURCES core/closed_form_opencv_test.cc
                 LIBS handeye_opencv::calib3d handeye_opencv::core)

# refine/
foreach(test pose_manifold cost_functions view_costs prior_costs identifiability
             refinement
             covariance crlb dh_refinement joint_noise efficiency
             held_parameters leave_one_out_steps)
  handeye_add_test(refine_${test}_test SOURCES refine/${test}_test.cc
                   LIBS handeye::refine)
endforeach()
handeye_add_test(refine_rig_refinement_test
                 SOURCES refine/rig_refinement_test.cc LIBS handeye::refine)
handeye_add_test(refine_rig_noise_test
                 SOURCES refine/rig_noise_test.cc LIBS handeye::refine)
handeye_add_test(refine_wide_angle_test
                 SOURCES refine/wide_angle_test.cc LIBS handeye::refine)
handeye_add_test(refine_crlb_independent_test
                 SOURCES refine/crlb_independent_test.cc LIBS handeye::refine)
handeye_add_test(refine_noise_model_test SOURCES refine/noise_model_test.cc LIBS handeye::refine)
handeye_add_test(refine_noise_cause_test SOURCES refine/noise_cause_test.cc LIBS handeye::refine)
handeye_add_test(refine_noise_model_score_test SOURCES refine/noise_model_score_test.cc LIBS handeye::refine)
# The decisions at their thresholds: robot_noise auto's screen and
# likelihood ratio, the corner, view and pose-pair rejection.
foreach(test decision_robot_noise decision_rejection)
  handeye_add_test(refine_${test}_test SOURCES refine/${test}_test.cc
                   LIBS handeye::refine)
endforeach()
handeye_add_test(refine_pose_samples_test SOURCES refine/pose_samples_test.cc LIBS handeye::refine)
handeye_add_test(refine_sandwich_covariance_test
                 SOURCES refine/sandwich_covariance_test.cc LIBS handeye::refine)
handeye_add_test(refine_pose_outlier_fixed_point_test
                 SOURCES refine/pose_outlier_fixed_point_test.cc LIBS handeye::refine)
handeye_add_test(refine_kinematic_chain_refine_test
                 SOURCES refine/kinematic_chain_refine_test.cc
                         refine/kinematic_test_util.h
                 LIBS handeye::refine)
handeye_add_test(refine_urdf_refine_test
                 SOURCES refine/urdf_refine_test.cc refine/kinematic_test_util.h
                 LIBS handeye::refine)

# io/formats/
foreach(test dataset_io dataset_poses dataset_samples dataset_models result_io
             atomic_file sha256 report_data_io dataset_refusals dataset_rig
             camera_file)
  handeye_add_test(io_formats_${test}_test SOURCES io/formats/${test}_test.cc
                   LIBS handeye::formats)
endforeach()
handeye_add_test(io_formats_json_writer_test SOURCES io/formats/json_writer_test.cc
                 LIBS handeye::formats yaml-cpp)
handeye_add_test(io_formats_exports_test SOURCES io/formats/exports_test.cc
                 LIBS handeye::formats)
handeye_add_test(io_formats_robot_model_io_test
                 SOURCES io/formats/robot_model_io_test.cc
                 LIBS handeye::formats)
handeye_add_test(io_formats_urdf_chain_test
                 SOURCES io/formats/urdf_chain_test.cc
                 LIBS handeye::formats)

handeye_add_test(io_formats_dataset_time_offset_test
                 SOURCES io/formats/dataset_time_offset_test.cc
                 LIBS handeye::formats)
handeye_add_test(io_formats_camera_provenance_test
                 SOURCES io/formats/camera_provenance_test.cc
                 LIBS handeye::formats)

# The fuzzers' seeds, replayed through the readers and importers.
handeye_add_test(io_formats_fuzz_seeds_test SOURCES io/formats/fuzz_seeds_test.cc
                 LIBS handeye::formats handeye::import handeye::vision)
target_compile_definitions(io_formats_fuzz_seeds_test PRIVATE
  HANDEYE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# io/import/
foreach(test importers visp industrial tabb csv streams folder)
  handeye_add_test(io_import_${test}_test SOURCES io/import/${test}_test.cc
                   LIBS handeye::import)
endforeach()

# The README's "Bring your own data" blocks, read from README.md itself.
handeye_add_test(io_import_readme_snippets_test
                 SOURCES io/import/readme_snippets_test.cc
                 LIBS handeye::import)
target_compile_definitions(io_import_readme_snippets_test PRIVATE
  HANDEYE_README="${PROJECT_SOURCE_DIR}/README.md")

# Files written by cv::FileStorage in the test; the importer has no OpenCV.
handeye_add_test(io_import_opencv_pairs_test
                 SOURCES io/import/opencv_pairs_test.cc
                 LIBS handeye::import handeye_opencv::core)

# io/vision/
foreach(test render detect pnp charuco marker modified_circle_grid intrinsics
             wide_angle intrinsics_covariance)
  handeye_add_test(io_vision_${test}_test SOURCES io/vision/${test}_test.cc
                   LIBS handeye::vision)
endforeach()
target_link_libraries(io_vision_charuco_test PRIVATE handeye_opencv::aruco)
# Writes its PNG and JPEG test files with libpng and libjpeg directly.
handeye_add_test(io_vision_image_file_test
                 SOURCES io/vision/image_file_test.cc
                 LIBS handeye::vision PNG::PNG JPEG::JPEG)
# Writes its TIFF, WebP, PNM and BMP test files with libtiff, libwebp,
# libnetpbm and stb_image_write directly.
handeye_add_test(io_vision_image_formats_test
                 SOURCES io/vision/image_formats_test.cc
                 LIBS handeye::vision PNG::PNG JPEG::JPEG TIFF::TIFF
                      handeye_image::webp handeye_image::stb
                      handeye_image::netpbm)

# io/report/
# The headless-browser screenshot test reads the PNG back with
# io/vision/image_file.
foreach(test report_html report_plots report_noise)
  handeye_add_test(io_report_${test}_test SOURCES io/report/${test}_test.cc
                   LIBS handeye::report)
  target_link_libraries(io_report_${test}_test PRIVATE handeye::vision)
  target_compile_definitions(io_report_${test}_test PRIVATE
    HANDEYE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# find_package(handeye) from a downstream project against the installed tree.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 300)

# tools/: built with HANDEYE_BUILD_TOOLS (the default); without it these
# suites are left out, and configure says so.
if(NOT HANDEYE_BUILD_TOOLS)
  message(STATUS "HANDEYE_BUILD_TOOLS=OFF: the tools/ tests are not built")
  return()
endif()

# tools/calib/: the pipeline library.
handeye_add_test(tools_calib_plan_test SOURCES tools/calib/plan_test.cc LIBS handeye::calib)
handeye_add_test(tools_calib_plan_noise_test
                 SOURCES tools/calib/plan_noise_test.cc LIBS handeye::calib)
handeye_add_test(tools_calib_calibrate_rig_test
                 SOURCES tools/calib/calibrate_rig_test.cc LIBS handeye::calib)

# tools/bench/: the OpenCV adapter's convention, the progress lines.
handeye_add_test(tools_bench_opencv_test SOURCES tools/bench/bench_opencv_test.cc
                 LIBS handeye::bench)
handeye_add_test(tools_bench_progress_test
                 SOURCES tools/bench/bench_progress_test.cc
                 LIBS handeye::bench)

# tools/cli/: the handeye command, run as a user runs it.
foreach(test handeye_cli bench_cli detect_cli calibrate_e2e report_cli
             import_chain relabel_guard cli_table rig_cli import_layouts
             robot_models_cli hostile_input_cli jackknife_cli diagnose_cli
             wide_angle_cli verify_cli simulate_rig_cli)
  handeye_add_test(tools_cli_${test}_test SOURCES tools/cli/${test}_test.cc
                   LIBS handeye::formats handeye::vision yaml-cpp)
  target_compile_definitions(tools_cli_${test}_test PRIVATE
    HANDEYE_BINARY="$<TARGET_FILE:handeye>")
  add_dependencies(tools_cli_${test}_test handeye)
endforeach()
target_compile_definitions(tools_cli_verify_cli_test PRIVATE
  HANDEYE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The bound that the simulate -> calibrate sigmas are checked against.
target_link_libraries(tools_cli_calibrate_e2e_test PRIVATE handeye::refine)
handeye_add_test(tools_cli_import_streams_cli_test
                 SOURCES tools/cli/import_streams_cli_test.cc
                 LIBS handeye::formats)
target_compile_definitions(tools_cli_import_streams_cli_test PRIVATE
  HANDEYE_BINARY="$<TARGET_FILE:handeye>")
add_dependencies(tools_cli_import_streams_cli_test handeye)

# tools/calib/: the pipeline as a library, without the command.
foreach(test calibrate calibrate_nees leave_one_out qa_verdict
             motion_diversity result_files result_files_interrupt
             result_numbers pose_only pose_only_mc
             report_next_views camera_model_check camera_or_robot
             progress overlays
             diagnose calibrate_conventions plausibility decision_limits
             camera_file_calibrate verify prior working_points calibrate_held)
  handeye_add_test(tools_calib_${test}_test
                   SOURCES tools/calib/${test}_test.cc
                           tools/calib/calib_test_util.h
                   LIBS handeye::calib)
endforeach()
# result.yaml read back by yaml-cpp itself, not the project's reader.
target_link_libraries(tools_calib_result_numbers_test PRIVATE yaml-cpp)
handeye_add_test(tools_cli_plan_cli_test SOURCES tools/cli/plan_cli_test.cc
                 LIBS handeye::formats yaml-cpp)
target_compile_definitions(tools_cli_plan_cli_test PRIVATE
  HANDEYE_BINARY="$<TARGET_FILE:handeye>")
add_dependencies(tools_cli_plan_cli_test handeye)

# python/: the module's pytest files, run by the interpreter it is built for
# (python/CMakeLists.txt), with the package and the built command.
if(TARGET handeye_python)
  foreach(test drop_in pipeline errors refcount readme)
    add_test(NAME python_${test}
             COMMAND ${HANDEYE_PYTHON_EXECUTABLE} -m pytest -q
                     -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${test}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${test} PROPERTIES
      TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HANDEYE_CLI=$<TARGET_FILE:handeye>;HANDEYE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
