find_package(benchmark REQUIRED)

# handeye_add_benchmark(<name> SOURCES <files...> LIBS <targets...>)
function(handeye_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# The OpenCV comparators come from tools/bench (HANDEYE_BUILD_TOOLS).
if(TARGET handeye::bench)
  handeye_add_benchmark(closed_form_benchmark
    SOURCES closed_form_benchmark.cc
    LIBS handeye::core handeye::bench)
else()
  message(STATUS "HANDEYE_BUILD_TOOLS=OFF: closed_form_benchmark is not built")
endif()
handeye_add_benchmark(refine_benchmark
  SOURCES refine_benchmark.cc
  LIBS handeye::refine)
# [more benchmarks]
handeye_add_benchmark(detect_benchmark
  SOURCES detect_benchmark.cc
  LIBS handeye::vision)
handeye_add_benchmark(plan_benchmark
  SOURCES plan_benchmark.cc
  LIBS handeye::calib)
handeye_add_benchmark(leave_one_out_benchmark
  SOURCES leave_one_out_benchmark.cc
  LIBS handeye::calib)
