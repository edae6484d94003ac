# Finds what the Python module (python/, docs/python.md) needs: Debian's
# interpreter (/usr/bin/python3, never whichever python3 comes first on PATH),
# its headers (python3-dev), pybind11 (pybind11-dev) and numpy (python3-numpy).
# Sets ODOCAL_PYTHON_DEPS_FOUND, the default of the option ODOCAL_PYTHON.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter")
endif()
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
set(ODOCAL_PYTHON_DEPS_FOUND OFF)
if(Python3_Development.Module_FOUND AND pybind11_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE odocal_numpy_status OUTPUT_QUIET ERROR_QUIET)
  if(odocal_numpy_status EQUAL 0)
    set(ODOCAL_PYTHON_DEPS_FOUND ON)
  endif()
endif()
if(NOT ODOCAL_PYTHON_DEPS_FOUND)
  message(STATUS "python3-dev, pybind11-dev or python3-numpy not found: "
                 "ODOCAL_PYTHON defaults to OFF (scripts/setup installs them)")
endif()
