# The Python package `ringtune` (pybind11 over the C++ API). The build tree holds an importable
# package in ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python), and `cmake --install` puts it
# in RINGTUNE_PYTHON_INSTALL_DIR under the prefix (Debian: lib/python3/dist-packages for /usr,
# lib/python3.X/dist-packages for /usr/local, the directories Debian's python3 searches).
set(RINGTUNE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/ringtune)

# NO_EXTRAS: no link-time optimisation (the libraries are not built with it; a quicker link).
pybind11_add_module(ringtune_python MODULE NO_EXTRAS ringtune_module.cc convert.cc py_config.cc)
set_target_properties(ringtune_python PROPERTIES
  OUTPUT_NAME _ringtune
  LIBRARY_OUTPUT_DIRECTORY ${RINGTUNE_PYTHON_PACKAGE_DIR})
target_link_libraries(ringtune_python PRIVATE ringtune::ringtune)
target_include_directories(ringtune_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ringtune_python PRIVATE ${RINGTUNE_WARNINGS})

# The pure-Python part of the package, copied next to the extension at build time.
set(RINGTUNE_PYTHON_FILES ringtune/__init__.py)
set(copied)
foreach(f IN LISTS RINGTUNE_PYTHON_FILES)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f}
            ${CMAKE_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f} COMMENT "Copying python/${f}")
  list(APPEND copied ${CMAKE_BINARY_DIR}/python/${f})
endforeach()
# The report reader the plot script uses (tuner/cli/plot/ringtune_reports.py) as
# ringtune/_reports.py, and the repository's JSON schemas it validates against.
set(RINGTUNE_PYTHON_EXTRA ${PROJECT_SOURCE_DIR}/tuner/cli/plot/ringtune_reports.py)
set(RINGTUNE_PYTHON_EXTRA_AS _reports.py)
file(GLOB RINGTUNE_SCHEMA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.schema.json)
add_custom_command(OUTPUT ${RINGTUNE_PYTHON_PACKAGE_DIR}/_reports.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${RINGTUNE_PYTHON_EXTRA}
          ${RINGTUNE_PYTHON_PACKAGE_DIR}/_reports.py
  DEPENDS ${RINGTUNE_PYTHON_EXTRA} COMMENT "Copying ringtune_reports.py as ringtune/_reports.py")
list(APPEND copied ${RINGTUNE_PYTHON_PACKAGE_DIR}/_reports.py)
foreach(f IN LISTS RINGTUNE_SCHEMA_FILES)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${RINGTUNE_PYTHON_PACKAGE_DIR}/schemas/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${RINGTUNE_PYTHON_PACKAGE_DIR}/schemas/${name}
    DEPENDS ${f} COMMENT "Copying schemas/${name}")
  list(APPEND copied ${RINGTUNE_PYTHON_PACKAGE_DIR}/schemas/${name})
endforeach()
add_custom_target(ringtune_python_files ALL DEPENDS ${copied})
add_dependencies(ringtune_python ringtune_python_files)

install(TARGETS ringtune_python LIBRARY DESTINATION ${RINGTUNE_PYTHON_INSTALL_DIR}/ringtune)
install(FILES ${RINGTUNE_PYTHON_FILES} DESTINATION ${RINGTUNE_PYTHON_INSTALL_DIR}/ringtune)
install(FILES ${RINGTUNE_PYTHON_EXTRA} DESTINATION ${RINGTUNE_PYTHON_INSTALL_DIR}/ringtune
        RENAME ${RINGTUNE_PYTHON_EXTRA_AS})
install(FILES ${RINGTUNE_SCHEMA_FILES} DESTINATION ${RINGTUNE_PYTHON_INSTALL_DIR}/ringtune/schemas)

if(RINGTUNE_BUILD_TESTS)
  # One ctest test per pytest file (Python.test_NAME), run by the interpreter the module was
  # built for, against the build tree's package and CLI.
  file(GLOB RINGTUNE_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t IN LISTS RINGTUNE_PYTEST_FILES)
    get_filename_component(stem ${t} NAME_WE)
    add_test(NAME Python.${stem}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})  # not python/: its ringtune/ lacks the extension
    set_tests_properties(Python.${stem} PROPERTIES TIMEOUT 900 LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RINGTUNE_BIN=$<TARGET_FILE:ringtune>;RINGTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
