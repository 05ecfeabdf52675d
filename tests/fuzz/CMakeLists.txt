# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -B build-fuzz -DHANDEYE_FUZZ=ON
# which instruments the whole project (see the top-level CMakeLists.txt).
# scripts/fuzz.sh builds and runs every one of them.
function(handeye_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

handeye_fuzzer(dataset_fuzzer handeye::formats)
handeye_fuzzer(result_fuzzer handeye::formats)
handeye_fuzzer(visp_fuzzer handeye::import)
handeye_fuzzer(industrial_fuzzer handeye::import)
handeye_fuzzer(csv_fuzzer handeye::import)
handeye_fuzzer(streams_fuzzer handeye::import)
handeye_fuzzer(opencv_pairs_fuzzer handeye::import)
handeye_fuzzer(image_fuzzer handeye::vision)
handeye_fuzzer(urdf_fuzzer handeye::formats)
handeye_fuzzer(tiff_fuzzer handeye::vision)
handeye_fuzzer(webp_fuzzer handeye::vision)
handeye_fuzzer(bmp_fuzzer handeye::vision)
handeye_fuzzer(pnm_fuzzer handeye::vision)
