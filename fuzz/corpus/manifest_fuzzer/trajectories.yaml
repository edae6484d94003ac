format: odocal/1
robot: {counts_per_rev: 2796.8, wheel_diameter_left_m: 0.084, wheel_diameter_right_m: 0.085, wheelbase_m: 0.2}
experiment: {type: trajectories}
runs:
  - {id: loop-01, encoders: ccw-01.csv, ground_truth: loop-01-gt.csv}
  - id: "loop-02"
    direction: ccw
    encoders: "cw-01.csv"
    ground_truth: loop-01-gt.csv
    end: {x_m: .nan, y_m: 1}
notes: &a [1, *a]
