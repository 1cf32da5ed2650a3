cmake_minimum_required(VERSION 3.18)
project(ringtune VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RINGTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RINGTUNE_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(RINGTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RINGTUNE_FUZZ "Build the libFuzzer config target (clang only, see tests/fuzz/)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Results must not depend on the compiler's choice of fused multiply-adds.
add_compile_options(-ffp-contract=off)
set(RINGTUNE_WARNINGS -Wall -Wextra)

if(RINGTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version string with the git hash, for reports.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE RINGTUNE_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RINGTUNE_GIT_HASH)
  set(RINGTUNE_GIT_HASH "unknown")
endif()

add_subdirectory(core)
add_subdirectory(objectives)
add_subdirectory(tuner)

if(RINGTUNE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RINGTUNE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

if(RINGTUNE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
