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
# [closed-form tests]
# [camera / target / scene tests]
