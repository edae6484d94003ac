target_sources(odocal PRIVATE
  csv.cc
  csv_number.cc
  csv_scan.cc
  dataset_loader.cc
  dataset_summary.cc
  dataset_writer.cc
  manifest_parser.cc
  manifest_runs.cc
  motion_log.cc
  optiodom_reader.cc
  run_counts.cc
  run_logs.cc
  truth_sensor_fields.cc
  yaml_fields.cc
  yaml_subset.cc)
