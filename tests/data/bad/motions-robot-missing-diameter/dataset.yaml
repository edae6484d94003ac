format: odocal/1
robot:
  wheelbase_m: 0.385
experiment:
  type: relative_motions
runs:
  - id: drive-01
    motions: drive-01.csv
