# bench: the Google Benchmark harness (see bench_main.cc for what it measures and the targets).
#   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-bench --target ringtune_bench -j2
#   build-bench/bin/ringtune_bench
add_executable(ringtune_bench bench_main.cc floor.cc)
target_link_libraries(ringtune_bench PRIVATE ringtune::eval benchmark::benchmark)
target_include_directories(ringtune_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ringtune_bench PRIVATE ${RINGTUNE_WARNINGS})
