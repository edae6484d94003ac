format: odocal/1
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.15
  wheelbase_m: 0.385
experiment:
  type: trajectories
runs:
  - id: loop-01
    ground_truth: loop-01-gt.csv
