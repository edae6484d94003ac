target_sources(odocal PRIVATE
  covariance.cc
  global_start.cc
  noise_groups.cc
  problem.cc
  refinement.cc
  segment_predictions.cc
  terms.cc)
