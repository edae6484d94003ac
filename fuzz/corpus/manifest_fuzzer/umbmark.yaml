format: odocal/1
name: seed
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.15
  wheelbase_m: 0.385
  counter_bits: 16
experiment:
  type: umbmark
  side_m: 0.5
  speed_mps: 0.2
  dt_s: 0.1
measurement:
  position_std_m: 0.01
  yaw_std_rad: 0.005
runs:
  - id: cw-01
    direction: cw
    encoders: cw-01.csv
    end: {x_m: 0.0123, y_m: -0.0456, yaw_rad: 0.0012}
  - id: ccw-01
    direction: ccw
    end: {x_m: 0.01, y_m: 0.02}
truth: {E_b: 0.99, E_d: 0.99, E_s: 1.0, diameter_model: avg}
