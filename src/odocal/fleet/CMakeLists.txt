target_sources(odocal PRIVATE
  batch.cc
  batch_resume.cc
  calibrate.cc
  report.cc
  report_legend.cc
  report_panels.cc
  report_plot_area.cc
  report_runs.cc
  result_json.cc
  result_table.cc
  ros_params.cc
  text_format.cc)
