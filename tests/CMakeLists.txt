include(GoogleTest)

add_library(odocal_test_util STATIC test_util/cli.cc)
target_compile_definitions(odocal_test_util PRIVATE ODOCAL_BINARY="$<TARGET_FILE:odocal_cli>")
target_include_directories(odocal_test_util PUBLIC ${PROJECT_SOURCE_DIR}/tests
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(odocal_test_util PUBLIC odocal GTest::gtest)
add_dependencies(odocal_test_util odocal_cli)

# Core.
odocal_add_test(kinematics_test internal/diff_drive_kinematics_test.cc)
odocal_add_test(simulation_test simulation_test.cc)
odocal_add_test(cli_test apps/cli_test.cc)

# Datasets.

# Closed forms and calibration.

# Refinement.
