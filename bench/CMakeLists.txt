# Benchmarks (Google Benchmark); scripts/bench.sh runs them and writes CSV under out/bench/.
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE sbcorla benchmark::benchmark)
add_executable(bench_asymtre bench_asymtre.cpp)
target_link_libraries(bench_asymtre PRIVATE sbcorla fmt::fmt)
add_executable(bench_el bench_el.cpp)
target_link_libraries(bench_el PRIVATE sbcorla fmt::fmt)
add_executable(bench_eca bench_eca.cpp)
target_link_libraries(bench_eca PRIVATE sbcorla fmt::fmt)
