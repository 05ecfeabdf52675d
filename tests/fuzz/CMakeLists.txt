# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -B build-fuzz -DHANDEYE_FUZZ=ON
# which instruments the whole project (see the top-level CMakeLists.txt).
add_executable(dataset_fuzzer dataset_fuzzer.cc)
target_link_libraries(dataset_fuzzer PRIVATE handeye::formats)
target_link_options(dataset_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(dataset_fuzzer PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
