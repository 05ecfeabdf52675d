# The pipeline that joins io/ and refine/, and the handeye command.
add_library(handeye_pipeline STATIC
  axyb_mapping.h
  pipeline.h pipeline.cc
)
target_link_libraries(handeye_pipeline PUBLIC handeye::core handeye::io
                      handeye::refine)

add_executable(handeye
  handeye_main.cc
  commands.h
  command_flags.h command_flags.cc
  common_flags.cc
  exit_codes.h
  simulate_flags.h
  command_simulate.cc
  command_calibrate.cc
  command_import.cc
)
target_link_libraries(handeye PRIVATE handeye_pipeline gflags glog::glog
                      handeye_opencv::imgcodecs)
set_target_properties(handeye PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS handeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
