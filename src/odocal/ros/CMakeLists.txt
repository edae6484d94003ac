target_sources(odocal PRIVATE
  bag_import.cc
  config.cc
  messages.cc
  report.cc
  runs.cc
  wheel_logs.cc)
