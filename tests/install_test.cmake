# Installs the build tree to a fresh prefix, builds examples/cpp against the installed package
# out of tree, runs it and checks its output. Run by ctest (Install.*):
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -DCONFIG=... -P install_test.cmake
# With -DPYTHON=... -DPYTHON_DIR=... (the Python package's install directory under the prefix),
# it also imports the installed package with that interpreter, from the prefix only.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})
foreach(f include/ringtune/ringtune.h bin/ringtune share/ringtune/ringtune_plot.py
          lib/cmake/ringtune/ringtuneConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Only the CLI sees CLI11: no installed header may include it.
file(GLOB_RECURSE headers ${prefix}/include/ringtune/*.h)
foreach(h IN LISTS headers)
  file(READ ${h} text)
  if(text MATCHES "CLI/CLI[.]hpp")
    message(FATAL_ERROR "${h} includes CLI11")
  endif()
endforeach()

# The example, out of tree, against the prefix only (not the build tree).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/example
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -Dringtune_DIR=${prefix}/lib/cmake/ringtune)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example -j2)
run(${WORK_DIR}/example/ringtune_example)
message(STATUS "example output:\n${run_output}")
if(NOT run_output MATCHES "simulate: 6000 steps, completed"
   OR NOT run_output MATCHES "evaluate k=0.5: settling_time"
   OR NOT run_output MATCHES "evaluate k=1: settling_time")
  message(FATAL_ERROR "unexpected example output:\n${run_output}")
endif()
# The installed CLI runs too, and finds its plot script under share/ringtune.
run(${prefix}/bin/ringtune --version)

# The Python package: installed under the prefix, importable from there (not the build tree),
# and working.
if(PYTHON)
  foreach(f ringtune/__init__.py)
    if(NOT EXISTS ${prefix}/${PYTHON_DIR}/${f})
      message(FATAL_ERROR "not installed: ${PYTHON_DIR}/${f}")
    endif()
  endforeach()
  # The check is a file: a list-valued argument would split the code at its semicolons.
  file(WRITE ${WORK_DIR}/import_check.py [=[
import sys
import ringtune
assert ringtune.__file__.startswith(sys.argv[1]), ringtune.__file__
cfg = ringtune.load_config("builtin:paper_case2_damped")
print("python:", ringtune.__file__, cfg.simulate()["metrics"]["overshoot"])
]=])
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON}
      ${WORK_DIR}/import_check.py ${prefix}/${PYTHON_DIR})
  message(STATUS "python output:\n${run_output}")
  if(NOT run_output MATCHES "python: .* 0")
    message(FATAL_ERROR "unexpected python output:\n${run_output}")
  endif()
endif()
