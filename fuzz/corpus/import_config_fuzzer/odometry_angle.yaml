robot: {wheel_diameter_left_m: 0.15, wheel_diameter_right_m: 0.151, wheelbase_m: 0.4}
experiment: {type: umbmark, side_m: 2.0}
wheels: {source: angle, topic: /drivers, left_field: drivers[0].measured_travel, right_field: drivers[1].measured_travel}
ground_truth: {source: odometry, topic: /odom, drifts: true}
runs: {rest_s: 0.5, ends_file: ends.csv}
