# The pipeline that joins io/ and refine/, and the handeye command.
add_library(handeye_pipeline STATIC
  axyb_mapping.h
  pipeline.h pipeline.cc
  report_builder.h report_builder.cc report_motion.cc report_loo.cc
  report_assemble.cc
)
target_link_libraries(handeye_pipeline PUBLIC handeye::core handeye::io
                      handeye::refine)

# `handeye bench`: accuracy against the Cramer-Rao bound and OpenCV, speed,
# real data (a library so that tests can reach CramerRaoBound and the
# OpenCV comparators).
add_library(handeye_bench STATIC
  bench_json.h bench_opencv.h bench_opencv.cc
  bench_accuracy.h bench_accuracy.cc bench_trial.h bench_trial.cc
  bench_speed.h bench_speed.cc
  bench_real.h bench_real.cc bench_tables.cc
)
target_link_libraries(handeye_bench PUBLIC handeye_pipeline
                      handeye_opencv::calib3d)

add_executable(handeye
  handeye_main.cc
  commands.h
  command_flags.h command_flags.cc
  common_flags.cc
  exit_codes.h
  simulate_flags.h
  command_simulate.cc
  command_calibrate.cc
  calibrate_outputs.h calibrate_outputs.cc
  command_import.cc
  command_detect.cc
  command_bench.cc
  command_report.cc
)
target_link_libraries(handeye PRIVATE handeye_pipeline handeye_bench gflags
                      glog::glog handeye_opencv::imgcodecs)
set_target_properties(handeye PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS handeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
