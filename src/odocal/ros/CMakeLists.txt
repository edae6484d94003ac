target_sources(odocal PRIVATE
  bag_import.cc
  bag_info.cc
  config.cc
  input.cc
  messages.cc
  report.cc
  runs.cc
  truth_checks.cc
  wheel_logs.cc)
