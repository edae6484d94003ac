format: odocal/1
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.15
  wheelbase_m: 0.385
experiment:
  type: umbmark
  side_m: 1.0
runs:
  - id: cw-01
    direction: cw
    encoders: cw-01.csv
    end: {x_m: 0.01, y_m: -0.02, yaw_rad: 0.001}
    motions: drive-01.csv
