cmake_minimum_required(VERSION 3.25)
project(excavator_digging_controller
  VERSION 0.1.0
  DESCRIPTION "Computed-torque + PD position-force digging controller (Andrade-Cetto & Koivo) with its HIL harness"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable lands in <build>/bin so tools and tests find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(EXCAVATOR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EXCAVATOR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(EXCAVATOR_WERROR "Treat warnings as errors" ON)
option(EXCAVATOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXCAVATOR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; instruments everything with ASan and UBSan)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

include(cmake/ExcavatorWarnings.cmake)
include(cmake/ExcavatorTesting.cmake)

# Bottom to top: each layer may use only the ones above it in this list (docs/ARCHITECTURE.md).
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(plant_sim)
add_subdirectory(tools)

# install(), the CMake package config and the Debian packages (tools/package).
include(cmake/ExcavatorInstall.cmake)

if(EXCAVATOR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
