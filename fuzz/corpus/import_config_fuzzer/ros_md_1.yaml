name: jackal-07                  # optional; default: the bag's file name
robot:                           # the nominal parameters (what the controller uses)
  wheel_diameter_m: 0.196        # or wheel_diameter_left_m + wheel_diameter_right_m
  wheelbase_m: 0.43              # the geometric wheel separation
  counts_per_rev: 10000          # ticks: required; joint_state / odometry: the resolution
  skid_steer: false              # true: E_b up to 2.5 (see "Skid steer")
experiment:
  type: umbmark                  # umbmark | trajectories
  side_m: 4.0                    # umbmark: the square side
measurement:                     # optional, as in dataset.yaml
  position_std_m: 0.01
  yaw_std_rad: 0.005
wheels:
  source: joint_state            # joint_state | ticks | odometry
  topic: /joint_states
  left_joint: front_left_wheel   # joint_state: joint names in JointState.name
  right_joint: front_right_wheel
  # ticks: left_field: drivers[0].ticks   right_field: drivers[1].ticks   counter_bits: 16
  stamp: header                  # header (default) | log
ground_truth:                    # optional for umbmark with runs.ends_file
  source: pose                   # pose | tf | odometry
  topic: /mocap/robot/pose       # tf: default /tf
  # tf: parent_frame: world   child_frame: robot
  up_axis: z                     # z (default) | y
  stamp: header                  # header (default) | log
runs:                            # optional; the defaults are shown
  rest_s: 1.0                    # a rest: both wheels still this long
  still_m: 0.002                 # "still": each wheel's travel within this band (m of arc)
  min_distance_m: 0.5            # shorter motions are dropped and counted
  ends_file: ends.csv            # umbmark: tape-measured ends (relative to this file)
