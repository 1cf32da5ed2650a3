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
option(RINGTUNE_PEERS "Require pagmo2 for bench/peer_pagmo and its smoke test" OFF)
option(RINGTUNE_FUZZ "Build the libFuzzer config target (clang only, see tests/fuzz/)" OFF)
option(RINGTUNE_DOCS "Require Doxygen for the docs target (the C++ API reference) and its test" OFF)

# The Python package (python/): on by default when pybind11 and NumPy are found for Debian's
# python3 (/usr/bin/python3 is preferred to any other python3 on PATH; -DPython_EXECUTABLE=...
# chooses another). Off by default in a sanitizer build: an ASan-instrumented extension cannot
# be loaded into an uninstrumented interpreter.
set(RINGTUNE_PYTHON_DEFAULT OFF)
if(NOT RINGTUNE_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter")
  endif()
  find_package(Python 3.7 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python_FOUND AND Python_NumPy_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(RINGTUNE_PYTHON_DEFAULT ON)
    endif()
  endif()
endif()
# ringtune-mpi (tuner/mpi/): on by default when an MPI (OpenMPI: libopenmpi-dev) is found;
# -DRINGTUNE_MPI=ON makes a missing MPI a configure error.
if(NOT DEFINED RINGTUNE_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  set(RINGTUNE_MPI_DEFAULT ${MPI_CXX_FOUND})
else()
  set(RINGTUNE_MPI_DEFAULT ${RINGTUNE_MPI})
endif()
option(RINGTUNE_MPI "Build ringtune-mpi (OpenMPI), see tuner/mpi/" ${RINGTUNE_MPI_DEFAULT})
if(RINGTUNE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_program(RINGTUNE_MPIEXEC NAMES mpirun mpiexec REQUIRED)
  message(STATUS "ringtune-mpi: MPI ${MPI_CXX_VERSION}, tests launch ${RINGTUNE_MPIEXEC}")
endif()
option(RINGTUNE_PYTHON "Build the Python package (pybind11, NumPy), see python/" ${RINGTUNE_PYTHON_DEFAULT})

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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One static library per module, ringtune_NAME, exported as ringtune::NAME. Public headers live
# under include/ringtune/NAME/; private ones next to the sources (found from the project root).
function(ringtune_add_library name)
  add_library(ringtune_${name} ${ARGN})
  add_library(ringtune::${name} ALIAS ringtune_${name})
  set_target_properties(ringtune_${name} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(ringtune_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(ringtune_${name} PRIVATE ${RINGTUNE_WARNINGS})
  set_property(GLOBAL APPEND PROPERTY RINGTUNE_LIBRARIES ringtune_${name})
endfunction()

add_subdirectory(core)
add_subdirectory(objectives)
add_subdirectory(tuner)

# The umbrella target: every module.
add_library(ringtune_all INTERFACE)
add_library(ringtune::ringtune ALIAS ringtune_all)
set_target_properties(ringtune_all PROPERTIES EXPORT_NAME ringtune)
target_link_libraries(ringtune_all INTERFACE ringtune_report)

# Install: headers, libraries, the CLI, the plot script and a CMake package config.
get_property(RINGTUNE_ALL_LIBRARIES GLOBAL PROPERTY RINGTUNE_LIBRARIES)
install(TARGETS ${RINGTUNE_ALL_LIBRARIES} ringtune_all EXPORT ringtuneTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ringtune DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ringtuneTargets NAMESPACE ringtune::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ringtune)
configure_package_config_file(cmake/ringtuneConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ringtuneConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ringtune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ringtuneConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ringtuneConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ringtuneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ringtune)

if(RINGTUNE_PYTHON)
  find_package(Python 3.7 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # Where `cmake --install` puts the package, relative to the prefix: on Debian (whose python3
  # uses the posix_local scheme) lib/python3.X/dist-packages, which its python3 searches under
  # both /usr and /usr/local; elsewhere the interpreter's own platlib.
  if(NOT DEFINED RINGTUNE_PYTHON_INSTALL_DIR)
    execute_process(COMMAND ${Python_EXECUTABLE} -c
      "import sysconfig as s; d = getattr(s, 'get_default_scheme', lambda: '')() == 'posix_local'; v = s.get_python_version(); print('lib/python%s/dist-packages' % v if d else s.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
      OUTPUT_VARIABLE python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE python_rc)
    if(NOT python_rc EQUAL 0 OR NOT python_dir)
      message(FATAL_ERROR "cannot ask ${Python_EXECUTABLE} for its package directory")
    endif()
    set(RINGTUNE_PYTHON_INSTALL_DIR ${python_dir} CACHE STRING
      "Install directory of the Python package, relative to the prefix")
  endif()
  message(STATUS "Python package: ${Python_EXECUTABLE}, installs to <prefix>/${RINGTUNE_PYTHON_INSTALL_DIR}")
endif()

# The C++ API reference from the public headers' /// comments: `cmake --build build --target
# docs` writes build/docs/api/html/index.html. Without RINGTUNE_DOCS a missing Doxygen only
# leaves the target out; with it, the configure fails instead.
if(RINGTUNE_DOCS)
  find_package(Doxygen REQUIRED)
else()
  find_package(Doxygen QUIET)
endif()
if(DOXYGEN_FOUND)
  set(RINGTUNE_DOCS_DIR ${PROJECT_BINARY_DIR}/docs/api)
  configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RINGTUNE_DOCS_DIR}
    COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/docs/Doxyfile
    COMMENT "C++ API reference: ${RINGTUNE_DOCS_DIR}/html/index.html"
    VERBATIM)
endif()

if(RINGTUNE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RINGTUNE_PYTHON)
  add_subdirectory(python)  # after tests: its pytest files are ctest tests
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
