file(GLOB RINGTUNE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(ringtune_tests ${RINGTUNE_TEST_SOURCES})
target_link_libraries(ringtune_tests PRIVATE ringtune_tuner GTest::gtest GTest::gtest_main)
target_compile_definitions(ringtune_tests PRIVATE
  RINGTUNE_BIN="$<TARGET_FILE:ringtune>"
  RINGTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RINGTUNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(ringtune_tests ringtune)
include(GoogleTest)
gtest_discover_tests(ringtune_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
