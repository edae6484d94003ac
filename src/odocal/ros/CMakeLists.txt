target_sources(odocal PRIVATE
  bag_import.cc
  bag_info.cc
  bag_streams.cc
  clock_offset.cc
  config.cc
  config_fields.cc
  input.cc
  messages.cc
  motions.cc
  report.cc
  runs.cc
  truth_checks.cc
  wheel_logs.cc)
