# One test executable per module, each linking only the module it tests:
#   core_*.cc -> ringtune::core, objectives_*.cc -> ringtune::objectives, config_*.cc ->
#   ringtune::config, eval_*.cc -> ringtune::eval, tune_*.cc -> ringtune::tune, report_*.cc ->
#   ringtune::report.
# cli_*.cc link no ringtune library: they only run the ringtune binary. integration_*.cc check
# the binary's output against the library (ringtune::ringtune). install_test.cmake installs to a
# temporary prefix and builds examples/cpp against it, out of tree.
include(GoogleTest)

# ctest labels (ctest -L / -LE; ctest --print-labels lists them), one per test:
#   unit     one module's tests, no binary run (core, objectives, config, eval, tune, report)
#   e2e      the real binaries end to end (cli, integration, bench smoke runs)
#   slow     end-to-end runs sized for a Release build (hundreds of evaluations, the shipped
#            paper_tune): the sanitizer build leaves them to the Release stage
#   release  meaningful only in a plain Release build: an RSS bound and the readers' tests under
#            `ulimit -v` (the sanitizers' shadow memory breaks both), and the install test (its
#            example links no sanitizer runtime)
#   mpi      ringtune-mpi under mpirun
#   python   the Python package's pytest files
set(RINGTUNE_SLOW_TESTS
  "CliFaults.*:CliSanity.PassesOnTheShippedConfig:CliOutput.ASecondTuneOnTheSameOut*:PaperTune.*")
set(RINGTUNE_RELEASE_TESTS "Hostile.SimulateCsvDoesNotHoldTheSeriesInMemory:HostileReaders.*")

function(ringtune_test_executable name pattern)
  set(sources)
  foreach(p IN LISTS pattern)
    file(GLOB more CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${p})
    list(APPEND sources ${more})
  endforeach()
  if(NOT sources)
    message(FATAL_ERROR "no test sources match ${pattern}")
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${RINGTUNE_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    RINGTUNE_BIN="$<TARGET_FILE:ringtune>"
    RINGTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RINGTUNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(${name} ringtune)  # the CLI and integration tests run the real binary
  if(name MATCHES "_(cli|integration)_tests$")
    # Each test is discovered once: the slow ones, the Release-only ones, then the rest.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${RINGTUNE_SLOW_TESTS}"
                         PROPERTIES TIMEOUT 900 LABELS slow)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${RINGTUNE_RELEASE_TESTS}"
                         PROPERTIES TIMEOUT 900 LABELS release)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "-${RINGTUNE_SLOW_TESTS}:${RINGTUNE_RELEASE_TESTS}"
                         PROPERTIES TIMEOUT 900 LABELS e2e)
  elseif(name MATCHES "_mpi_tests$")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS mpi)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS unit)
  endif()
endfunction()

ringtune_test_executable(ringtune_core_tests "core_*.cc" ringtune::core)
ringtune_test_executable(ringtune_objectives_tests "objectives_*.cc" ringtune::objectives)
ringtune_test_executable(ringtune_config_tests "config_*.cc" ringtune::config)
ringtune_test_executable(ringtune_eval_tests "eval_*.cc" ringtune::eval)
ringtune_test_executable(ringtune_tune_tests "tune_*.cc" ringtune::tune)
# glog, to check that the library leaves it to the host (tune_drivers_test.cc).
find_package(glog QUIET CONFIG)
if(TARGET glog::glog)
  target_link_libraries(ringtune_tune_tests PRIVATE glog::glog)
else()
  target_link_libraries(ringtune_tune_tests PRIVATE Ceres::ceres)  # brings glog along
endif()
ringtune_test_executable(ringtune_report_tests "report_*.cc" ringtune::report)
ringtune_test_executable(ringtune_cli_tests "cli_*.cc" nlohmann_json::nlohmann_json)
ringtune_test_executable(ringtune_integration_tests "integration_*.cc" ringtune::ringtune)

# ringtune-mpi against ringtune (mpirun with 1, 2 and 3 ranks, oversubscribed). With
# RINGTUNE_MPI=OFF there is no ringtune-mpi and so no Mpi* test: .ci/run configures with
# RINGTUNE_MPI=ON, which fails the configure when OpenMPI is missing.
if(RINGTUNE_MPI)
  ringtune_test_executable(ringtune_mpi_tests "mpi_*.cc" nlohmann_json::nlohmann_json)
  target_compile_definitions(ringtune_mpi_tests PRIVATE
    RINGTUNE_MPI_BIN="$<TARGET_FILE:ringtune-mpi>" RINGTUNE_MPIEXEC="${RINGTUNE_MPIEXEC}")
  add_dependencies(ringtune_mpi_tests ringtune-mpi)
  # The scaling script at a toy size: it fails if the output lines differ between rank counts.
  # (Its timings at this size are noise; only the identity is checked.)
  add_test(NAME Bench.MpiScalingSmoke
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/mpi_scaling.py
            --ringtune-mpi $<TARGET_FILE:ringtune-mpi> --mpirun ${RINGTUNE_MPIEXEC}
            --ranks 1 2 3 --scenarios 6 --evaluations 3 --repeats 1 --tune-budget 8)
  set_tests_properties(Bench.MpiScalingSmoke PROPERTIES TIMEOUT 300 LABELS mpi
    PASS_REGULAR_EXPRESSION "evaluate lines byte-identical at ranks 1 2 3")
endif()

# Install, then build and run the C++ example against the installed package, out of tree.
add_test(NAME Install.ExampleBuildsAgainstTheInstalledPackage
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -DCXX=${CMAKE_CXX_COMPILER} -DCONFIG=$<CONFIG>
          "-DPYTHON=$<$<BOOL:${RINGTUNE_PYTHON}>:${Python_EXECUTABLE}>"
          -DPYTHON_DIR=${RINGTUNE_PYTHON_INSTALL_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(Install.ExampleBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 900
                     LABELS release)

# The program the API reference's main page shows (docs/api-mainpage.md \include's it), built
# against the build tree and run: the page's example compiles, runs and tunes.
add_executable(ringtune_quickstart ${PROJECT_SOURCE_DIR}/examples/cpp/quickstart.cc)
target_link_libraries(ringtune_quickstart PRIVATE ringtune::ringtune)
target_compile_options(ringtune_quickstart PRIVATE ${RINGTUNE_WARNINGS})
add_test(NAME Example.QuickstartRuns COMMAND ringtune_quickstart)
set_tests_properties(Example.QuickstartRuns PROPERTIES TIMEOUT 300 LABELS e2e
  PASS_REGULAR_EXPRESSION
  "evaluate: 6 scenarios, [0-6] settled, settling_time [0-9.e+-]+ s, overshoot [0-9.e+-]+ m\ntune: 40 evaluations, stopped on budget, [1-9][0-9]* front points\nknee: mu1 ")

# The README and the manual: relative links resolve (files and headings), the README stays at
# most 300 lines, no page names a tracker letter.
# The pareto figures' layout, through the plotting functions (tests/plot_figures_test.py).
add_test(NAME CliPlot.ParetoFiguresLogAxesColourBarAndOffScaleOutliers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures_test.py
                 $<TARGET_FILE:ringtune> ${PROJECT_SOURCE_DIR})
set_tests_properties(CliPlot.ParetoFiguresLogAxesColourBarAndOffScaleOutliers PROPERTIES
                     TIMEOUT 300 LABELS e2e)

add_test(NAME Docs.LinksResolve
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.LinksResolve PROPERTIES LABELS docs)

# The C++ API reference builds with no Doxygen warning: every public class, function and member
# documented, no broken reference.
if(DOXYGEN_FOUND)
  add_test(NAME Docs.ApiReferenceHasNoWarnings
    COMMAND ${CMAKE_COMMAND} -DDOXYGEN=$<TARGET_FILE:Doxygen::doxygen>
            -DDOXYFILE=${PROJECT_BINARY_DIR}/docs/Doxyfile -DDOCS_DIR=${RINGTUNE_DOCS_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.cmake)
  set_tests_properties(Docs.ApiReferenceHasNoWarnings PROPERTIES TIMEOUT 300 LABELS docs)
endif()

# The peer benchmark (bench/peer_hv.py) at a tiny budget: it runs ringtune, Optuna's NSGA-II
# and random search through the real binary, and fails if its hypervolume of ringtune's front
# differs from the report's (one normalisation for all). Debian's python3, which has optuna.
add_test(NAME Bench.PeerHypervolumeSmoke
  COMMAND /bin/sh -c "set -e; j=$(mktemp); out=$(/usr/bin/python3 '${PROJECT_SOURCE_DIR}/bench/peer_hv.py' \
    --ringtune '$<TARGET_FILE:ringtune>' --budgets 6 12 --seeds 1 --threads 1 \
    --methods ringtune nsga2 random --set sim.T=20 --set scenarios.generators.0.count=3 --json $j); \
    echo \"$out\"; for m in ringtune nsga2 random; do \
    echo \"$out\" | grep -Eq \"^$m +[0-9.]+; [0-9.]+, [0-9.]+\"; done; \
    /usr/bin/python3 -c \"import json,sys; r=json.load(open(sys.argv[1]))['results']; \
[sys.exit('%s: %s' % (m, r[m])) for m in r if r[m]['6']['1']['evaluations'] != 6 or \
r[m]['12']['1']['evaluations'] != 12 or (m != 'ringtune' and r[m]['6']['1']['hv'] > r[m]['12']['1']['hv'])]\" $j; rm -f $j")
set_tests_properties(Bench.PeerHypervolumeSmoke PROPERTIES TIMEOUT 300 LABELS e2e)


# The page of `ringtune html` in headless chromium (tests/browser/html_page_test.py): drawn
# points, brushing against the report's values, a real click on the knee and the card's gains
# bit for bit, for a tune and a compare report. Screenshots: build/tests/browser/*.png.
add_test(NAME Browser.HtmlPage
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/html_page_test.py
          --ringtune $<TARGET_FILE:ringtune> --artefacts ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(Browser.HtmlPage PROPERTIES TIMEOUT 900 LABELS browser)
