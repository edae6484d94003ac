robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, counts_per_rev: 4096}
experiment: {type: relative_motions}
wheels: {source: ticks, topic: /ticks, left_field: left, right_field: right, counter_bits: 16}
gyro: {topic: /imu, stamp: log, clock_offset_s: -0.25}
