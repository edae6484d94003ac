target_sources(odocal PRIVATE
  covariance.cc
  default_start.cc
  global_start.cc
  noise_groups.cc
  problem.cc
  refinement.cc
  segment_predictions.cc
  terms.cc)
