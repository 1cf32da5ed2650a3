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
          share/ringtune/ringtune_reports.py share/ringtune/schemas/pareto.schema.json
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
# The main page's program, against the installed package.
run(${WORK_DIR}/example/ringtune_quickstart)
message(STATUS "quickstart output:\n${run_output}")
if(NOT run_output MATCHES "evaluate: 6 scenarios, "
   OR NOT run_output MATCHES "\ntune: 40 evaluations, stopped on budget, [1-9][0-9]* front points\n"
   OR NOT run_output MATCHES "\nknee: mu1 ")
  message(FATAL_ERROR "unexpected quickstart output:\n${run_output}")
endif()
# The installed CLI runs too, and finds its plot script under share/ringtune.
run(${prefix}/bin/ringtune --version)

# No installed header holds the model's kernel, the SIMD lanes or the config visitors.
foreach(h IN LISTS headers)
  file(READ ${h} text)
  if(text MATCHES "immintrin[.]h|vector_size|namespace lane|namespace internal|Visit[A-Z][A-Za-z]*Archive")
    message(FATAL_ERROR "${h} exposes an internal: ${CMAKE_MATCH_0}")
  endif()
endforeach()

# The bits do not depend on the user's flags: ringtune_bits, built once with the example's flags
# and once with -O3 -march=native -ffp-contract=fast, recomputes what the installed CLI wrote.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/example-fast
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -Dringtune_DIR=${prefix}/lib/cmake/ringtune
    "-DCMAKE_CXX_FLAGS=-O3 -march=native -ffp-contract=fast")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example-fast -j2 --target ringtune_bits)
set(gains 3 1.5 0.4 2.5 0.8)
foreach(name paper_sturn paper_case1_gradient paper_sturn_ff)
  run(${prefix}/bin/ringtune simulate builtin:${name} --json ${WORK_DIR}/${name}.sim.json)
  run(${prefix}/bin/ringtune evaluate builtin:${name} --gains mu1=3,mu2=1.5,k=0.4,k2=2.5,k3=0.8
      --json ${WORK_DIR}/${name}.eval.json)
  foreach(build example example-fast)
    run(${WORK_DIR}/${build}/ringtune_bits builtin:${name} ${WORK_DIR}/${name}.sim.json
        ${WORK_DIR}/${name}.eval.json ${gains})
    message(STATUS "${build} ${name}: ${run_output}")
    if(NOT run_output MATCHES "bits: 18 values identical")
      message(FATAL_ERROR "${build} ${name}: ${run_output}")
    endif()
  endforeach()
endforeach()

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
# read_report validates against the installed package's copy of the schemas.
report = ringtune.load_config("builtin:ci_sanity", {"sim.T": 5}).tune(budget=4, threads=1)
assert len(ringtune.read_report(report)["id"]) == len(report["pareto"])
print("python:", ringtune.__file__, cfg.simulate()["metrics"]["overshoot"])
]=])
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON}
      ${WORK_DIR}/import_check.py ${prefix}/${PYTHON_DIR})
  message(STATUS "python output:\n${run_output}")
  if(NOT run_output MATCHES "python: .* 0")
    message(FATAL_ERROR "unexpected python output:\n${run_output}")
  endif()
endif()
