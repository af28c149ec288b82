cmake_minimum_required(VERSION 3.22)
project(sbcorla VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Schema-based multi-robot coalition planning and chunk learning (SB-CoRLA)")

option(SBCORLA_BUILD_TESTS "Build the unit tests" ON)
option(SBCORLA_BUILD_BENCH "Build the benchmarks" ON)
option(SBCORLA_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SBCORLA_BUILD_PYTHON "Build the Python module sbcorla (python/; needs pybind11 and Python 3's headers)" ON)
set(SBCORLA_FUZZ_COVERAGE all CACHE STRING
    "What the fuzz targets see coverage of: all (every project target) or inputs (the readers and the command)")
set_property(CACHE SBCORLA_FUZZ_COVERAGE PROPERTY STRINGS all inputs)
set(SBCORLA_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(SBCORLA_WITH_MPI "Spread studies and EL's islands over MPI ranks (needs OpenMPI: Debian's libopenmpi-dev)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code everywhere: the static layers also link into the Python
# module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)  # COIN-OR CBC (Debian: coinor-libcbc-dev), the exact solver
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # cpp-httplib (Debian: libcpp-httplib-dev), the server
if(SBCORLA_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # MPI's C interface, from C++: not the removed C++ bindings
  find_package(MPI COMPONENTS CXX)  # OpenMPI (Debian: libopenmpi-dev), `mpirun ... sbcorla experiment`
  if(NOT MPI_CXX_FOUND)
    message(STATUS "sbcorla: no MPI found: built without it (studies and islands run in one process)")
    set(SBCORLA_WITH_MPI OFF)
  endif()
endif()
# The learned store's PostgreSQL backend (postgresql:// locations), on libpqxx (Debian:
# libpqxx-dev): built when it is found, unless turned off.
pkg_check_modules(PQXX IMPORTED_TARGET GLOBAL libpqxx)
option(SBCORLA_WITH_POSTGRESQL "Build the learned store's PostgreSQL backend (needs libpqxx)" ${PQXX_FOUND})
if(SBCORLA_WITH_POSTGRESQL AND NOT PQXX_FOUND)
  message(FATAL_ERROR "SBCORLA_WITH_POSTGRESQL needs libpqxx (Debian: libpqxx-dev)")
endif()
message(STATUS "sbcorla: PostgreSQL backend ${SBCORLA_WITH_POSTGRESQL}")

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
add_subdirectory(web)  # the page of `sbcorla serve`, bundled with esbuild when web/node_modules is there
if(SBCORLA_BUILD_FUZZ AND SBCORLA_FUZZ_COVERAGE STREQUAL "inputs")
  # Only the code that reads what the fuzzers write is instrumented, so that the tests built
  # in the same tree run at the sanitizers' speed (CI's sanitizer tree holds both).
  target_compile_options(sbcorla_io PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(sbcorla_cli_lib PRIVATE -fsanitize=fuzzer-no-link)
  # The chunk readers and the online events, file by file: their layers' searches stay at speed.
  set(fuzzed_sources chunks/chunk_json.cpp chunks/chunk_text.cpp chunks/chunk_check.cpp chunks/coalition_text.cpp
      online/online_event.cpp service/chunk_exchange.cpp service/online_driver.cpp)
  list(TRANSFORM fuzzed_sources PREPEND ${PROJECT_SOURCE_DIR}/src/)
  set_source_files_properties(${fuzzed_sources} TARGET_DIRECTORY sbcorla_chunks
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

# The Python module, when pybind11 and Python's headers are there. Debian's python3 is the
# one the tests and `pip install .` use; another python3 first on PATH (pyenv) is not. A
# sanitizer or fuzzing build leaves it out: its runtime cannot load into a plain python3.
if(SBCORLA_BUILD_PYTHON AND (SBCORLA_SANITIZE OR SBCORLA_BUILD_FUZZ))
  message(STATUS "sbcorla: Python module off in a sanitizer or fuzzing build")
elseif(SBCORLA_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "sbcorla: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
    set(SBCORLA_PYTHON_MODULE ON)  # tests/ adds the pytest suite
    add_subdirectory(python)
  else()
    message(STATUS "sbcorla: Python module not built: needs pybind11 (Debian: pybind11-dev) and Python 3's "
                   "headers (python3-dev); found Python3=${Python3_FOUND}, pybind11=${pybind11_FOUND}")
  endif()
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
