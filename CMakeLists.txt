cmake_minimum_required(VERSION 3.16)
project(handeye VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HANDEYE_BUILD_TESTS "Build the unit tests" ON)
option(HANDEYE_BUILD_TOOLS "Build tools/: the pipeline library, the bench, the handeye command" ON)
option(HANDEYE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(HANDEYE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(HANDEYE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(HANDEYE_BUILD_PYTHON
       "Build the Python module into build/python/handeye (not with HANDEYE_SANITIZE or HANDEYE_FUZZ)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(HANDEYE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HANDEYE_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HANDEYE_SANITIZE)
  # Debian's static libceres.a is built with Eigen's plain-malloc setting,
  # which Eigen 3.4 turns off under ASan; without this, memory allocated by
  # one side is freed by the other ("free on address which was not
  # malloc()-ed") in every problem with more than 16 parameters.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # UBSan's `null` and `alignment` checks instrument every pointer
  # dereference of the Eigen and Ceres templates and cost about a third of
  # the build's time; AddressSanitizer already stops on a null dereference,
  # and a misaligned Eigen operand faults in its aligned SSE loads, so both
  # are left to those. Every other UBSan check stays on.
  add_compile_options(-fsanitize=address,undefined
                      -fno-sanitize=null,alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(glog REQUIRED)
find_package(gflags REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
# SHA-256 of dataset files (io/formats) and XML of ViSP's camera files
# (io/import): Debian libssl-dev and libtinyxml2-dev.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(tinyxml2 REQUIRED)
# URDF robot models (io/formats): Debian liburdfdom-dev.
find_package(urdfdom REQUIRED)
# Only the OpenCV modules the project uses (Debian ships no CMake config
# without the full libopencv-dev meta package).
include(HandeyeOpenCV)
handeye_find_opencv(core imgproc calib3d aruco)
# Image files (io/vision/image_file): libpng and libjpeg-turbo, not OpenCV's
# imgcodecs (which brings in GDAL, GDCM, poppler and a hundred more shared
# libraries to load at every start).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
# TIFF (libtiff), WebP (libwebp), BMP (stb_image) and PNM (libnetpbm).
find_package(TIFF REQUIRED)
include(HandeyeImageLibs)
handeye_find_image_libs()

include(HandeyeLibrary)
add_subdirectory(core)
add_subdirectory(refine)
add_subdirectory(io)
if(HANDEYE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
# The Python module (python/): not in a sanitizer build, whose instrumented
# extension an uninstrumented interpreter cannot load without LD_PRELOAD.
if(HANDEYE_BUILD_PYTHON AND HANDEYE_BUILD_TOOLS AND NOT HANDEYE_SANITIZE
   AND NOT HANDEYE_FUZZ)
  add_subdirectory(python)
endif()
if(HANDEYE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDEYE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(HANDEYE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installed, exported package: find_package(handeye) in a downstream project.
install(EXPORT handeyeTargets
        NAMESPACE handeye::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
configure_package_config_file(
  cmake/handeyeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/handeyeConfigVersion.cmake
              cmake/HandeyeOpenCV.cmake
              cmake/HandeyeImageLibs.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handeye)
