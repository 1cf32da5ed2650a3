# bench: the Google Benchmark harness (see bench_main.cc for what it measures and the targets).
#   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-bench --target ringtune_bench -j2
#   build-bench/bin/ringtune_bench
add_executable(ringtune_bench bench_main.cc bench_batch.cc bench_step.cc floor.cc setup.cc)
target_link_libraries(ringtune_bench PRIVATE ringtune::eval benchmark::benchmark)
target_include_directories(ringtune_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ringtune_bench PRIVATE ${RINGTUNE_WARNINGS})

# peer_pagmo: pagmo2's multi-objective maco and ihs driving `ringtune evaluate --stdin`, a peer
# for bench/peer_hv.py (--methods maco maco63 ihs --pagmo build/bin/peer_pagmo). Standalone (no
# ringtune library). Built when pagmo is found (Debian's libpagmo-dev); RINGTUNE_PEERS=ON (as
# .ci/run configures) makes a missing pagmo fail the configure instead, so that the peer's smoke
# test (Bench.PagmoPeerSmoke) cannot drop out silently.
if(RINGTUNE_PEERS)
  find_package(Pagmo REQUIRED)
else()
  find_package(Pagmo QUIET)
endif()
if(Pagmo_FOUND)
  add_executable(peer_pagmo peer_pagmo.cc)
  target_link_libraries(peer_pagmo PRIVATE Pagmo::pagmo nlohmann_json::nlohmann_json)
  target_compile_options(peer_pagmo PRIVATE ${RINGTUNE_WARNINGS})
  # The pagmo2 peers at a toy size: maco and ihs make exactly the budget's evaluations, and
  # maco's 6-evaluation prefix has no more hypervolume than its 12 (ihs plans its run by the
  # budget, so it is run at each budget).
  if(RINGTUNE_BUILD_TESTS)
    add_test(NAME Bench.PagmoPeerSmoke
      COMMAND /bin/sh -c "set -e; j=$(mktemp); out=$(/usr/bin/python3 '${PROJECT_SOURCE_DIR}/bench/peer_hv.py' \
        --ringtune '$<TARGET_FILE:ringtune>' --pagmo '$<TARGET_FILE:peer_pagmo>' --budgets 6 12 --seeds 1 \
        --threads 1 --methods maco ihs --set sim.T=20 --set scenarios.generators.0.count=3 --json $j); \
        echo \"$out\"; for m in maco ihs; do echo \"$out\" | grep -Eq \"^$m +[0-9.]+; [0-9.]+, [0-9.]+\"; done; \
        /usr/bin/python3 -c \"import json,sys; r=json.load(open(sys.argv[1]))['results']; \
  [sys.exit('%s: %s' % (m, r[m])) for m in r if r[m]['6']['1']['evaluations'] != 6 or \
  r[m]['12']['1']['evaluations'] != 12 or (m == 'maco' and r[m]['6']['1']['hv'] > r[m]['12']['1']['hv'])]\" $j; rm -f $j")
    set_tests_properties(Bench.PagmoPeerSmoke PROPERTIES TIMEOUT 300 LABELS e2e)
  endif()
else()
  message(STATUS "pagmo not found (libpagmo-dev): bench/peer_pagmo is skipped")
endif()
