# A downstream project: finds the installed handeye package and links it.
cmake_minimum_required(VERSION 3.16)
project(handeye_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(handeye REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE handeye::core)
