# The handeye executable: flag parsing (gflags only here), printing, exit
# codes. Thin: the work is in handeye::calib and handeye::bench.
add_executable(handeye
  handeye_main.cc
  commands.h
  command_flags.h command_flags.cc
  common_flags.cc
  exit_codes.h
  stage.h stage.cc
  simulate_flags.h
  command_simulate.cc simulate_rig.cc
  command_calibrate.cc
  command_import.cc
  command_detect.cc
  intrinsics_flag.h intrinsics_flag.cc
  command_bench.cc
  command_report.cc
  command_plan.cc
  print_warnings.cc
  command_diagnose.cc
  command_verify.cc
  point_flags.h point_flags.cc
)
target_link_libraries(handeye PRIVATE handeye::calib handeye::bench gflags
                      glog::glog)
# `handeye import` (command_import.cc).
target_link_libraries(handeye PRIVATE handeye::import)
set_target_properties(handeye PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS handeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
