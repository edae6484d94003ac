# The Python package `odocal` (docs/python.md): the extension odocal._odocal
# on the public API, and the pure-Python package around it. In the build
# tree it is laid out as ${PROJECT_BINARY_DIR}/python/odocal/, which the
# tests put on PYTHONPATH; `cmake --install` puts it in
# ${ODOCAL_PYTHON_INSTALL_DIR}/odocal/, where Debian's python3 finds it.
if(NOT ODOCAL_PYTHON_DEPS_FOUND)
  message(FATAL_ERROR "ODOCAL_PYTHON needs /usr/bin/python3 with python3-dev, "
                      "pybind11-dev and python3-numpy (scripts/setup)")
endif()
# Debian's python3 reads <prefix>/lib/python3.X/dist-packages for both /usr
# and /usr/local (lib/python3/dist-packages only under /usr).
set(ODOCAL_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where `cmake --install` puts the odocal Python package (relative to the prefix)")

# NO_EXTRAS: no link-time optimisation (minutes of linking on this machine).
pybind11_add_module(odocal_python MODULE NO_EXTRAS
  src/bind_batch.cc
  src/bind_dataset.cc
  src/bind_design.cc
  src/bind_result.cc
  src/bind_run.cc
  src/module.cc)
set(odocal_python_dir ${PROJECT_BINARY_DIR}/python/odocal)
set_target_properties(odocal_python PROPERTIES
  OUTPUT_NAME _odocal
  LIBRARY_OUTPUT_DIRECTORY ${odocal_python_dir})
target_include_directories(odocal_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(odocal_python PRIVATE odocal)
odocal_set_warnings(odocal_python)
# The static library goes into a shared object: src/CMakeLists.txt builds it
# position-independent outside the sanitizer build.

set(odocal_python_files __init__.py __init__.pyi py.typed)
foreach(file ${odocal_python_files})
  configure_file(odocal/${file} ${odocal_python_dir}/${file} COPYONLY)
  list(APPEND odocal_python_installed odocal/${file})
endforeach()
install(TARGETS odocal_python LIBRARY DESTINATION ${ODOCAL_PYTHON_INSTALL_DIR}/odocal)
install(FILES ${odocal_python_installed} DESTINATION ${ODOCAL_PYTHON_INSTALL_DIR}/odocal)

if(ODOCAL_BUILD_TESTS AND ODOCAL_BUILD_APPS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE odocal_pytest_status OUTPUT_QUIET ERROR_QUIET)
  if(odocal_pytest_status EQUAL 0)
    # One ctest per test file; -p no:cacheprovider keeps the source tree clean.
    foreach(test_file IN ITEMS test_dataset test_calibrate test_cli_equality
                               test_errors test_simulate_design test_batch
                               test_threads test_import_bag test_input_types
                               test_stub)
      add_test(NAME python.${test_file}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                       ${PROJECT_SOURCE_DIR}/tests/python/${test_file}.py)
      set_tests_properties(python.${test_file} PROPERTIES
        LABELS python TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ODOCAL_BINARY=$<TARGET_FILE:odocal_cli>;ODOCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  else()
    message(STATUS "python3-pytest not found: the Python tests are not registered")
  endif()
  # `pip install .` into a fresh venv (--system-site-packages) from this
  # source tree, offline; the installed package is imported and calibrates.
  add_test(NAME python.pip_install
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/python/pip_install_test.sh
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:odocal_cli>
                   ${PROJECT_BINARY_DIR}/pip-test)
  # The first run compiles the library (~200 CPU s; 23 min under the load
  # average of 18 of a shared machine): a generous limit.
  # COST: ctest -j starts the longest tests first, so that this one (a
  # compile of the library) does not start last and set the suite's wall time.
  set_tests_properties(python.pip_install PROPERTIES
    LABELS "python;install" TIMEOUT 3600 COST 1000
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  # The marked examples of README.md and docs/*.md (tests/docs/run_snippets.py),
  # run against this build: the command, the Python package, the bag fixtures.
  add_test(NAME docs.snippets
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/run_snippets.py
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(docs.snippets PROPERTIES LABELS "docs" TIMEOUT 900)
endif()

# The C++ side of python/bench/overhead.py (docs/python.md); built on demand.
add_executable(odocal_calibrate_timing EXCLUDE_FROM_ALL bench/calibrate_timing.cc)
set_target_properties(odocal_calibrate_timing PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/bench)
target_link_libraries(odocal_calibrate_timing PRIVATE odocal)
odocal_set_warnings(odocal_calibrate_timing)
