cmake_minimum_required(VERSION 3.16)
project(odocal VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ODOCAL_TOP_LEVEL ON)
else()
  set(ODOCAL_TOP_LEVEL OFF)
endif()
# The tests and benchmarks are on by default when their packages are there
# (GoogleTest, Google Benchmark), so that a machine with only the command's
# packages (`scripts/setup --cli`, `scripts/demo`) configures; `scripts/build`
# asks for them explicitly, and a missing package is then an error.
find_package(GTest QUIET)
find_package(benchmark QUIET)
set(odocal_tests_default OFF)
if(ODOCAL_TOP_LEVEL AND GTest_FOUND)
  set(odocal_tests_default ON)
endif()
set(odocal_benchmarks_default OFF)
if(ODOCAL_TOP_LEVEL AND benchmark_FOUND)
  set(odocal_benchmarks_default ON)
endif()
option(ODOCAL_BUILD_TESTS "Build the tests" ${odocal_tests_default})
option(ODOCAL_BUILD_APPS "Build the odocal command" ${ODOCAL_TOP_LEVEL})
option(ODOCAL_BUILD_BENCHMARKS "Build the benchmarks" ${odocal_benchmarks_default})
if(ODOCAL_TOP_LEVEL AND NOT GTest_FOUND)
  message(STATUS "GoogleTest not found: ODOCAL_BUILD_TESTS defaults to OFF "
                 "(scripts/setup installs it)")
endif()
if(ODOCAL_TOP_LEVEL AND NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: ODOCAL_BUILD_BENCHMARKS defaults to OFF "
                 "(scripts/setup installs it)")
endif()
option(ODOCAL_WERROR "Treat warnings as errors" OFF)
option(ODOCAL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(ODOCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen switches to its own aligned allocator when it sees ASan, but the
  # (unsanitized) Ceres library allocates with plain malloc: memory would be
  # freed by the other allocator. glibc malloc is 16-byte aligned on x86_64,
  # which is all Eigen needs here, so keep Eigen on malloc.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(OdocalHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)
if(ODOCAL_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(ODOCAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ODOCAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# The Python package (python/, docs/python.md); on by default when
# /usr/bin/python3, python3-dev, pybind11-dev and python3-numpy are there.
# Not in the sanitizer build: an ASan-instrumented extension cannot be loaded
# into the uninstrumented interpreter.
include(python/OdocalPython.cmake)
option(ODOCAL_PYTHON "Build the odocal Python package" ${ODOCAL_PYTHON_DEPS_FOUND})
if(ODOCAL_PYTHON AND ODOCAL_SANITIZE)
  message(STATUS "ODOCAL_SANITIZE: the Python package is not built nor tested")
elseif(ODOCAL_PYTHON)
  add_subdirectory(python)
endif()

# Installation: the library, its public headers, and a CMake package so that
# other projects can `find_package(odocal)` and link `odocal::odocal`.
include(CMakePackageConfigHelpers)
install(TARGETS odocal EXPORT odocalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/odocal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/odocal/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/odocal)
install(EXPORT odocalTargets NAMESPACE odocal::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/odocal)
configure_package_config_file(cmake/odocalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/odocalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/odocal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/odocalConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/odocalConfig.cmake
              ${PROJECT_BINARY_DIR}/odocalConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/odocal)
if(ODOCAL_BUILD_APPS)
  install(TARGETS odocal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
