cmake_minimum_required(VERSION 3.25)
project(cdr VERSION 0.1.0 LANGUAGES CXX)

# Probabilistic conflict detection and resolution (paper: multiple-model
# prediction, Monte Carlo PC, constrained list Viterbi search). See README.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Release-grade optimisation for the numerics even in RelWithDebInfo.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

option(CDR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CDR_BUILD_BENCH "Build cdr-bench" ON)
option(CDR_BUILD_LOAD "Build cdr-load and its capacity tests (tests/load)" ON)
# ON (scripts/test.sh): a test whose tool or package is missing stops the
# configuration instead of being left out with a warning, so a green suite
# means every test ran.
option(CDR_REQUIRE_ALL_TESTS "Fail when a test's tool or package is missing" OFF)
# Extra compile options for the test binaries in tests/ only, after the build
# type's flags (so -O1 wins over -O3); the libraries and programs under test
# keep theirs. .ci/run passes -O1: the gcc build of tests/ takes ~18 % less
# CPU, with the same results (no -ffast-math, no FP contraction in ISO C++).
set(CDR_TEST_COMPILE_OPTIONS "" CACHE STRING
  "Extra compile options for tests/ only (e.g. -O1); empty: the build type's")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CdrHelpers)
include(CdrSanitizers)  # CDR_SANITIZE, CDR_FUZZ; both off by default

find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED)  # headers only: Beast + Asio (server/http_server)
# GeographicLib 2.1 (Debian libgeographiclib-dev): its CMake module is not on
# CMake's path, its pkg-config file is. The geodetic form (api/geodetic.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET GLOBAL geographiclib)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# The one version string of every program (--version, cdr_build_info): the
# project's VERSION above, as the compile definition CDR_VERSION.
add_library(cdr_version INTERFACE)
target_compile_definitions(cdr_version INTERFACE CDR_VERSION="${PROJECT_VERSION}")
add_library(cdr::version ALIAS cdr_version)

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(api)
add_subdirectory(server)
add_subdirectory(clients)
if(CDR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CDR_BUILD_TESTS OR CDR_FUZZ)
  enable_testing()
endif()
if(CDR_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CDR_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  find_package(CURL REQUIRED)  # the tests' HTTP(S) client (tests/server/http_client.h)
  # Last directory added, so these reach tests/ and nothing else.
  add_compile_options(${CDR_TEST_COMPILE_OPTIONS})
  add_subdirectory(tests)
  # The test binaries labelled tsan-safe (cdr_cc_test LABELS): scripts/ci-tsan.sh.
  get_property(_cdr_tsan_safe GLOBAL PROPERTY CDR_TSAN_SAFE_TESTS)
  add_custom_target(tsan_safe_tests)
  if(_cdr_tsan_safe)
    add_dependencies(tsan_safe_tests ${_cdr_tsan_safe})
  endif()
endif()
