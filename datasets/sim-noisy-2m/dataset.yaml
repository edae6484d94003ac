format: odocal/1
name: "sim-noisy-2m"
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.14999999999999999
  wheelbase_m: 0.38500000000000001
experiment:
  type: umbmark
  side_m: 2
  speed_mps: 0.20000000000000001
  dt_s: 0.10000000000000001
measurement:
  position_std_m: 0.122
  yaw_std_rad: 0.01
runs:
  - id: "cw-01"
    direction: cw
    encoders: "cw-01.csv"
    end: {x_m: 0.099462073752077107, y_m: 0.094717401958840403, yaw_rad: -0.034634470166646315}
  - id: "cw-02"
    direction: cw
    encoders: "cw-02.csv"
    end: {x_m: 0.090898910966412866, y_m: 0.20154143386861123, yaw_rad: -0.039850805141855426}
  - id: "cw-03"
    direction: cw
    encoders: "cw-03.csv"
    end: {x_m: 0.15532624450510873, y_m: 0.1337389306608314, yaw_rad: -0.047714716584612987}
  - id: "cw-04"
    direction: cw
    encoders: "cw-04.csv"
    end: {x_m: -0.064836765900437549, y_m: 0.023900374576700953, yaw_rad: -0.049520992476362768}
  - id: "cw-05"
    direction: cw
    encoders: "cw-05.csv"
    end: {x_m: -0.028248905971061285, y_m: -0.15682049004258025, yaw_rad: -0.03667874099001709}
  - id: "ccw-01"
    direction: ccw
    encoders: "ccw-01.csv"
    end: {x_m: -0.19778279400633503, y_m: 0.24402708508989918, yaw_rad: -0.17609263107527792}
  - id: "ccw-02"
    direction: ccw
    encoders: "ccw-02.csv"
    end: {x_m: -0.24977980641445896, y_m: 0.20793909305016828, yaw_rad: -0.17106638687375145}
  - id: "ccw-03"
    direction: ccw
    encoders: "ccw-03.csv"
    end: {x_m: 0.021672249151112516, y_m: 0.27224368391490644, yaw_rad: -0.16473812237041363}
  - id: "ccw-04"
    direction: ccw
    encoders: "ccw-04.csv"
    end: {x_m: 0.045698329105193281, y_m: -0.060481214738873246, yaw_rad: -0.18704616282443909}
  - id: "ccw-05"
    direction: ccw
    encoders: "ccw-05.csv"
    end: {x_m: 0.17593479021640854, y_m: 0.1602725885367611, yaw_rad: -0.16681571948313367}
truth: {E_b: 1.01, E_d: 0.995, diameter_model: avg}
