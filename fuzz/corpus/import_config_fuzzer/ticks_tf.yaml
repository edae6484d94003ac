robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, counts_per_rev: 4096}
experiment: {type: trajectories}
bags: [drive.mcap]
wheels:
  source: ticks
  topic: /drivers
  left_field: drivers[0].measured_travel
  right_field: drivers[1].measured_travel
  counter_bits: 16
  stamp: log
ground_truth:
  source: tf
  parent_frame: world
  child_frame: robot
  mount: {x_m: 0.1, y_m: 0.0, yaw_rad: 0.0}
  clock_offset_s: estimate
gyro: {topic: /imu}
