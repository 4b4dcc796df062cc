cmake_minimum_required(VERSION 3.25)
project(servopneu VERSION 0.1.0 LANGUAGES C CXX)

# The layout mirrors the architecture (docs/architecture.md):
#   firmware/  embedded-safe, depends on nothing else
#   plant/     the physics twin, knows nothing of firmware/
#   sim/       joins firmware and plant: scenarios, closed loop, experiments
#   io/        host links (Modbus, web); apps/ the command line on top.
# Each layer compiles against an include root holding only what it may use
# (cmake/layers.cmake), so a forbidden include fails the build.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SERVOPNEU_WERROR "Treat warnings as errors" OFF)
option(SERVOPNEU_BUILD_TESTS "Build the tests" ON)
option(SERVOPNEU_BUILD_BENCH "Build the benchmarks" ON)

add_library(servopneu_warnings INTERFACE)
target_compile_options(servopneu_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                    $<$<BOOL:${SERVOPNEU_WERROR}>:-Werror>)
# GCC 12 reports false -Wrestrict positives inside std::string's operator+ at -O2
# (GCC bug 105329); the code is not at fault, so that one diagnostic is off for GCC 12.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(servopneu_warnings INTERFACE -Wno-restrict)
endif()

include(cmake/layers.cmake)

add_subdirectory(firmware)
add_subdirectory(plant)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(apps)
# The Python module servopneu (pybind11), built when Debian's pybind11-dev is installed.
add_subdirectory(python)

if(SERVOPNEU_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SERVOPNEU_BUILD_BENCH)
  add_subdirectory(bench)
endif()

add_subdirectory(targets)
