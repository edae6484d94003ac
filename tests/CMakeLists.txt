include(GoogleTest)

add_library(odocal_test_util STATIC test_util/cli.cc)
target_compile_definitions(odocal_test_util PRIVATE ODOCAL_BINARY="$<TARGET_FILE:odocal_cli>")
target_include_directories(odocal_test_util PUBLIC ${PROJECT_SOURCE_DIR}/tests
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(odocal_test_util PUBLIC odocal GTest::gtest)
add_dependencies(odocal_test_util odocal_cli)

# One test executable per part of src/odocal/ (and one for apps/): the
# tests mirror the source tree file for file (docs/testing.md). A part's
# tests are every *_test.cc under tests/<part>/.
foreach(part util bag core io sim closed refine methods design fleet ros apps architecture)
  file(GLOB_RECURSE part_tests CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*_test.cc)
  if(part_tests)
    odocal_add_test(${part}_test ${part_tests}
                    LIBS yaml-cpp nlohmann_json::nlohmann_json)
  endif()
endforeach()

# The bag and import tests write their fixtures with others' code
# (tests/bag/fixtures/, tests/ros/fixtures/): node with the npm packages of
# package-lock.json, and Debian's python3 with python3-rosbag. A missing tool
# fails those tests (scripts/setup installs them).
find_program(ODOCAL_NODE_EXECUTABLE NAMES node nodejs)
target_compile_definitions(bag_test PRIVATE
  ODOCAL_BAG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bag/fixtures"
  ODOCAL_NODE="${ODOCAL_NODE_EXECUTABLE}"
  ODOCAL_PYTHON3="/usr/bin/python3")
target_compile_definitions(ros_test PRIVATE
  ODOCAL_BAG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bag/fixtures"
  ODOCAL_ROS_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/ros/fixtures"
  ODOCAL_NODE="${ODOCAL_NODE_EXECUTABLE}")
target_compile_definitions(apps_test PRIVATE
  ODOCAL_BAG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bag/fixtures"
  ODOCAL_ROS_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/ros/fixtures"
  ODOCAL_NODE="${ODOCAL_NODE_EXECUTABLE}")
# The streaming measurement of docs/performance.md ("Reading bags").
add_executable(bag_read_throughput bag/read_throughput_main.cc)
target_link_libraries(bag_read_throughput PRIVATE odocal)
target_include_directories(bag_read_throughput PRIVATE
                           ${PROJECT_SOURCE_DIR}/src)
odocal_set_warnings(bag_read_throughput)

# libFuzzer targets (fuzz/, docs/datasets.md): a separate clang++ project built
# when clang++ is found, each run ODOCAL_FUZZ_SECONDS by ctest from its seed
# corpus. Not in the sanitize build: the fuzzers carry their own ASan+UBSan.
find_program(ODOCAL_CLANGXX NAMES clang++ clang++-14)
set(ODOCAL_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzzer runs under ctest")
# The five bag fuzzers and the relative-motions one run a shorter time each
# (CI's budget; docs/testing.md gives their executions per second and
# coverage).
set(ODOCAL_BAG_FUZZ_SECONDS 8 CACHE STRING
    "Seconds each bag fuzzer runs under ctest")
if(ODOCAL_CLANGXX AND NOT ODOCAL_SANITIZE)
  include(ExternalProject)
  ExternalProject_Add(odocal_fuzzers
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/fuzz
    BINARY_DIR ${PROJECT_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${ODOCAL_CLANGXX}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  foreach(fuzzer csv_fuzzer manifest_fuzzer)
    add_test(NAME fuzz.${fuzzer}
             COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.sh
                     ${PROJECT_BINARY_DIR}/fuzz/${fuzzer}
                     ${PROJECT_SOURCE_DIR}/fuzz/corpus/${fuzzer}
                     ${ODOCAL_FUZZ_SECONDS}
                     ${PROJECT_BINARY_DIR}/fuzz/work/${fuzzer}
                     ${PROJECT_SOURCE_DIR}/fuzz/${fuzzer}.dict)
    # COST: started among the first (python/CMakeLists.txt, pip_install).
    set_tests_properties(fuzz.${fuzzer} PROPERTIES TIMEOUT 600 COST 100)
  endforeach()
  foreach(fuzzer mcap_fuzzer sqlite_fuzzer ros1_fuzzer decoder_fuzzer
                 import_config_fuzzer motions_fuzzer)
    add_test(NAME fuzz.${fuzzer}
             COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.sh
                     ${PROJECT_BINARY_DIR}/fuzz/${fuzzer}
                     ${PROJECT_SOURCE_DIR}/fuzz/corpus/${fuzzer}
                     ${ODOCAL_BAG_FUZZ_SECONDS}
                     ${PROJECT_BINARY_DIR}/fuzz/work/${fuzzer}
                     ${PROJECT_SOURCE_DIR}/fuzz/${fuzzer}.dict)
    set_tests_properties(fuzz.${fuzzer} PROPERTIES TIMEOUT 300 COST 50)
  endforeach()
endif()

# The installed package: cmake --install into a temporary prefix, build
# examples/consumer against it, run it on a bundled dataset. Not in the
# sanitizer build (the consumer is built without the sanitizer flags, which
# cannot link against the instrumented library).
if(NOT ODOCAL_SANITIZE)
  add_test(NAME consumer_against_installed_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:odocal_cli>
                   ${PROJECT_SOURCE_DIR}/datasets/sim-noisy-2m)
  set_tests_properties(consumer_against_installed_package PROPERTIES
                       LABELS "fleet;install" TIMEOUT 900)
endif()

# docs/cli.md is the --help of every command, generated by scripts/cli-doc;
# this fails when it differs from what the binary prints now.
add_test(NAME cli_doc_is_current
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cli-doc --check
                 $<TARGET_FILE:odocal_cli>)
set_tests_properties(cli_doc_is_current PROPERTIES LABELS "apps" TIMEOUT 60)

# Independent cross-check.
# A pure-Python (stdlib only) second implementation of CONVENTIONS §2-§5, §7
# checks the odocal binary from the outside (docs/testing.md).
# Debian's interpreter, not whichever python3 comes first on PATH.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  # The include directions between the parts (docs/architecture.md), and a
  # self-test that planted violations are caught.
  add_test(NAME architecture.include_directions
           COMMAND ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME architecture.include_directions_self_test
           COMMAND ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py
                   --self-test)
  set_tests_properties(architecture.include_directions
                       architecture.include_directions_self_test
                       PROPERTIES LABELS "architecture" TIMEOUT 60)
  # The paths and identifiers the docs name exist, and docs/architecture.md's
  # table is the tree (tests/docs/check_references.py); a self-test that
  # planted faults are caught.
  add_test(NAME docs.references
           COMMAND ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.references_self_test
           COMMAND ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.py --self-test)
  set_tests_properties(docs.references docs.references_self_test
                       PROPERTIES LABELS "docs" TIMEOUT 60)
  add_test(NAME independent_cross_check
           COMMAND ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/tests/independent/check_conventions.py
                   --odocal $<TARGET_FILE:odocal_cli>
                   --datasets ${PROJECT_SOURCE_DIR}/datasets)
  set_tests_properties(independent_cross_check PROPERTIES
                       LABELS "independent" TIMEOUT 120)
  # The numpy twin of the relative-motions estimator against `calibrate
  # --json` (benchmarks/python/relative_motions.py). Registered where the
  # estimator is in the tree (src/odocal/refine/relative_motions.cc).
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/odocal/refine/relative_motions.cc)
    add_test(NAME independent.relative_motions_twin
             COMMAND ${Python3_EXECUTABLE}
                     ${CMAKE_CURRENT_SOURCE_DIR}/independent/relative_motions_twin_test.py
                     $<TARGET_FILE:odocal_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(independent.relative_motions_twin PROPERTIES
                         LABELS "independent" TIMEOUT 120
                         ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
else()
  message(STATUS "python3 not found: test independent_cross_check not registered")
endif()

# Fleet beyond one machine (docs/fleet.md "Clusters"): the Slurm job-array
# script on a one-node Slurm cluster that the test starts on localhost, and
# the Dask module on a LocalCluster of worker processes, each against one
# `odocal batch`. Exit 77 = skipped with the reason printed (no root, slurm-wlm
# / munge / python3-distributed missing, a daemon that does not come up). Not
# in the sanitizer build: they test the scripts around the binary, which the
# plain build's tests cover.
if(NOT ODOCAL_SANITIZE)
  add_test(NAME cluster.slurm_array
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_array_test.sh
                   $<TARGET_FILE:odocal_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cluster.slurm_array PROPERTIES
                       LABELS "cluster" TIMEOUT 180 SKIP_RETURN_CODE 77)
  if(Python3_Interpreter_FOUND)
    add_test(NAME cluster.dask
             COMMAND ${Python3_EXECUTABLE}
                     ${CMAKE_CURRENT_SOURCE_DIR}/cluster/dask_test.py
                     $<TARGET_FILE:odocal_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cluster.dask PROPERTIES
                         LABELS "cluster" TIMEOUT 180 SKIP_RETURN_CODE 77)
  endif()
endif()
