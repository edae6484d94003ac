mformat: odocal/1
name: motions
robot:
  counts_per_rev: 4096
  wheel_diameter_left_m: 0.15
  wheel_diameter_right_m: 0.151
  wheelbase_m: 0.385
experiment: {type: relative_motions}
measurement: {position_std_m: 0.002, yaw_std_rad: 0.001}
runs:
  - {id: a, motions: lidar.csv}
  - id: b
    motions: gyro.csv
truth: {E_b: 1.02, E_d: 0.99, E_s: 1.01, sensor_mount: {x_m: 0.1, y_m: 0, yaw_rad: -1.5}, gyro_bias_rad_s: 0.003}
