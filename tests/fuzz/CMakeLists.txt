# libFuzzer target for config loading and validation (RINGTUNE_FUZZ=ON).
#
# Needs clang (libFuzzer is part of compiler-rt) and is meant to be configured together with
# RINGTUNE_SANITIZE=ON, so that the library code it runs is built with ASan and UBSan too:
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DRINGTUNE_FUZZ=ON -DRINGTUNE_SANITIZE=ON -DRINGTUNE_BUILD_TESTS=OFF -DRINGTUNE_BUILD_BENCH=OFF
#   cmake --build build-fuzz --target ringtune_config_fuzzer -j2
#   mkdir -p /tmp/corpus && cp tests/fuzz/corpus/* /tmp/corpus/
#   ./build-fuzz/bin/ringtune_config_fuzzer -jobs=1 -max_total_time=600 /tmp/corpus
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RINGTUNE_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
if(NOT RINGTUNE_SANITIZE)
  message(WARNING "RINGTUNE_FUZZ without RINGTUNE_SANITIZE: memory errors and undefined "
                  "behaviour in the library will go unnoticed")
endif()

# Coverage feedback must come from the code under test, not only from the target's own file.
foreach(lib ringtune_core ringtune_objectives ringtune_config ringtune_eval ringtune_tune
    ringtune_report ringtune_cli)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_executable(ringtune_config_fuzzer config_fuzzer.cc)
target_link_libraries(ringtune_config_fuzzer PRIVATE ringtune::eval)
target_compile_options(ringtune_config_fuzzer PRIVATE ${RINGTUNE_WARNINGS} -fsanitize=fuzzer)
target_link_options(ringtune_config_fuzzer PRIVATE -fsanitize=fuzzer)

# The journal reader and the stdin line parser: every JSON input is fuzzed.
add_executable(ringtune_journal_fuzzer journal_fuzzer.cc)
target_link_libraries(ringtune_journal_fuzzer PRIVATE ringtune::tune)
target_compile_options(ringtune_journal_fuzzer PRIVATE ${RINGTUNE_WARNINGS} -fsanitize=fuzzer)
target_link_options(ringtune_journal_fuzzer PRIVATE -fsanitize=fuzzer)

add_executable(ringtune_stdin_fuzzer stdin_fuzzer.cc)
target_link_libraries(ringtune_stdin_fuzzer PRIVATE ringtune::config)
target_compile_options(ringtune_stdin_fuzzer PRIVATE ${RINGTUNE_WARNINGS} -fsanitize=fuzzer)
target_link_options(ringtune_stdin_fuzzer PRIVATE -fsanitize=fuzzer)

# The report reader of pick, sensitivity, verify and --from-report (tuner/cli/pick.cc), on the
# reports of tune and sanity.
add_executable(ringtune_report_fuzzer report_fuzzer.cc)
target_link_libraries(ringtune_report_fuzzer PRIVATE ringtune_cli)
target_compile_options(ringtune_report_fuzzer PRIVATE ${RINGTUNE_WARNINGS} -fsanitize=fuzzer)
target_link_options(ringtune_report_fuzzer PRIVATE -fsanitize=fuzzer)
