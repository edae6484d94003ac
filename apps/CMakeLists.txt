# The odocal command: thin dispatch (odocal_main.cc) to one file per command.
add_executable(odocal_cli
  odocal_main.cc
  common_flags.cc
  output_paths.cc
  batch_resume.cc
  simulate.cc
  info.cc
  calibrate.cc
  batch.cc
  design_track.cc
  command_flags.cc
  validate.cc
  bag_input.cc
  bag_info.cc
  import.cc
  stop_signals.cc
)
set_target_properties(odocal_cli PROPERTIES OUTPUT_NAME odocal
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Public headers only: the same include path a consumer of the package has.
target_include_directories(odocal_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(odocal_cli PRIVATE odocal glog::glog gflags
                      yaml-cpp nlohmann_json::nlohmann_json)
odocal_set_warnings(odocal_cli)
