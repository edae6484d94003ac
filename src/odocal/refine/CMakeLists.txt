target_sources(odocal PRIVATE
  covariance.cc
  global_start.cc
  passes/indexed_passes.cc
  passes/screen.cc
  passes/value_passes.cc
  noise_groups.cc
  problem.cc
  refinement.cc
  solve_cascade.cc
  aligned_solve.cc
  ground_truth_alignment.cc
  options.cc
  segment_predictions.cc
  segmentation.cc
  stopping_rule.cc
  terms.cc
  validation.cc)
