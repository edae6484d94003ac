robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: relative_motions, interval_s: 0.8}
wheels: {source: joint_state, topic: /joint_states, left_joint: l, right_joint: r}
ground_truth: {source: odometry, topic: /lidar/odom, drifts: true, mount: {x_m: 0.2, y_m: -0.1, yaw_rad: 2.0}, clock_offset_s: estimate}
