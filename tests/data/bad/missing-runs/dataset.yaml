format: odocal/1
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.15
  wheelbase_m: 0.385
experiment:
  type: umbmark
  side_m: 1.0
