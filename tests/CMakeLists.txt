# One test executable per module, so each module's tests link only what they test:
#   core_*.cc -> ringtune_core_tests, objectives_*.cc -> ringtune_objectives_tests,
#   tuner_*.cc and cli_*.cc -> ringtune_tuner_tests.
include(GoogleTest)

function(ringtune_test_executable name pattern lib)
  set(sources)
  foreach(p IN LISTS pattern)
    file(GLOB more CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${p})
    list(APPEND sources ${more})
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${RINGTUNE_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    RINGTUNE_BIN="$<TARGET_FILE:ringtune>"
    RINGTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RINGTUNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(name STREQUAL "ringtune_tuner_tests")
    add_dependencies(${name} ringtune)  # the CLI tests run the real binary
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

ringtune_test_executable(ringtune_core_tests "core_*.cc" ringtune_core)
ringtune_test_executable(ringtune_objectives_tests "objectives_*.cc" ringtune_objectives)
ringtune_test_executable(ringtune_tuner_tests "tuner_*.cc;cli_*.cc" ringtune_tuner)
