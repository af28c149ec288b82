# libFuzzer targets (clang only): configure with CC=clang CXX=clang++ -DSBCORLA_BUILD_FUZZ=ON,
# or run scripts/fuzz.sh, which does that in build-fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SBCORLA_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()
foreach(target fuzz_problem_reader fuzz_solution_reader fuzz_chunk_import fuzz_online_events)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE sbcorla)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The command line itself, run in-process.
add_executable(fuzz_cli fuzz_cli.cpp)
target_link_libraries(fuzz_cli PRIVATE sbcorla_cli_lib)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
