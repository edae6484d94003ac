# Warnings for a target: -Wall -Wextra -Wpedantic, and -Werror behind ODOCAL_WERROR.
function(odocal_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ODOCAL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# odocal_add_test(name source... [LIBS lib...]): a GoogleTest executable whose
# tests are registered with ctest one by one.
function(odocal_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE odocal odocal_test_util GTest::gtest_main
                        GTest::gmock ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    ODOCAL_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets"
    ODOCAL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    ODOCAL_BINARY="$<TARGET_FILE:odocal_cli>")
  if(ODOCAL_SANITIZE)
    # tests/test_util/study.h: statistical studies run in the plain build.
    target_compile_definitions(${name} PRIVATE ODOCAL_SANITIZED=1)
  endif()
  odocal_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
