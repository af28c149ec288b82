cmake_minimum_required(VERSION 3.22)
project(sbcorla VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Schema-based multi-robot coalition planning and chunk learning (SB-CoRLA)")

option(SBCORLA_BUILD_TESTS "Build the unit tests" ON)
option(SBCORLA_BUILD_BENCH "Build the benchmarks" ON)
option(SBCORLA_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(SBCORLA_FUZZ_COVERAGE all CACHE STRING
    "What the fuzz targets see coverage of: all (every project target) or inputs (the readers and the command)")
set_property(CACHE SBCORLA_FUZZ_COVERAGE PROPERTY STRINGS all inputs)
set(SBCORLA_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)  # COIN-OR CBC (Debian: coinor-libcbc-dev), the exact solver

# Warnings and sanitizers are applied through an interface target so that every
# project target (library, CLI, tests, benches) is built the same way.
add_library(sbcorla_build_flags INTERFACE)
target_compile_features(sbcorla_build_flags INTERFACE cxx_std_20)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sbcorla_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
endif()
if(SBCORLA_BUILD_FUZZ AND SBCORLA_FUZZ_COVERAGE STREQUAL "all")
  # Coverage instrumentation for everything libFuzzer links against.
  target_compile_options(sbcorla_build_flags INTERFACE -fsanitize=fuzzer-no-link)
elseif(SBCORLA_BUILD_FUZZ AND NOT SBCORLA_FUZZ_COVERAGE STREQUAL "inputs")
  message(FATAL_ERROR "SBCORLA_FUZZ_COVERAGE must be all or inputs, got '${SBCORLA_FUZZ_COVERAGE}'")
endif()
if(SBCORLA_SANITIZE)
  target_compile_options(sbcorla_build_flags INTERFACE -fsanitize=${SBCORLA_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(sbcorla_build_flags INTERFACE -fsanitize=${SBCORLA_SANITIZE})
endif()

add_subdirectory(src)
add_subdirectory(apps/cli)
if(SBCORLA_BUILD_FUZZ AND SBCORLA_FUZZ_COVERAGE STREQUAL "inputs")
  # Only the code that reads what the fuzzers write is instrumented, so that the tests built
  # in the same tree run at the sanitizers' speed (CI's sanitizer tree holds both).
  target_compile_options(sbcorla_io PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(sbcorla_cli_lib PRIVATE -fsanitize=fuzzer-no-link)
endif()

if(SBCORLA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SBCORLA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(SBCORLA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
