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
odocal_add_test(dataset_test dataset_loader_test.cc optiodom_reader_test.cc
                apps/info_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(dataset_test PRIVATE
  ODOCAL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Closed forms and calibration.
odocal_add_test(calibration_test closed_form_test.cc calibration_test.cc
                apps/calibrate_cli_test.cc
                LIBS yaml-cpp nlohmann_json::nlohmann_json)

# Refinement.
odocal_add_test(refinement_test
  refinement_test.cc
  internal/residuals/end_pose_residual_test.cc
  internal/residuals/relative_pose_residual_test.cc)

# Track design.
odocal_add_test(track_design_test track_design_test.cc
                apps/design_track_cli_test.cc
                LIBS nlohmann_json::nlohmann_json)
