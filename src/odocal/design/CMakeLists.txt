target_sources(odocal PRIVATE
  cramer_rao.cc
  design_json.cc
  design_report.cc
  input_checks.cc
  monte_carlo.cc
  noise_model.cc
  track_design.cc
  validation.cc
)
