format: odocal/1
robot:
  wheel_diameter_m: 0.15
  wheelbase_m: 0.385
experiment:
  type: relative_motions
runs:
  - id: drive-01
    motions: drive-01.csv
