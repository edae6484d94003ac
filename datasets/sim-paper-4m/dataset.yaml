format: odocal/1
name: "sim-paper-4m"
robot:
  counts_per_rev: 10000
  wheel_diameter_m: 0.14999999999999999
  wheelbase_m: 0.38500000000000001
experiment:
  type: umbmark
  side_m: 4
  speed_mps: 0.20000000000000001
  dt_s: 0.10000000000000001
runs:
  - id: "cw-01"
    direction: cw
    encoders: "cw-01.csv"
    end: {x_m: 1.0941403524117947, y_m: 0.67124382053349663}
  - id: "cw-02"
    direction: cw
    encoders: "cw-02.csv"
    end: {x_m: 1.0941403524117947, y_m: 0.67124382053349663}
  - id: "cw-03"
    direction: cw
    encoders: "cw-03.csv"
    end: {x_m: 1.0941403524117947, y_m: 0.67124382053349663}
  - id: "cw-04"
    direction: cw
    encoders: "cw-04.csv"
    end: {x_m: 1.0941403524117947, y_m: 0.67124382053349663}
  - id: "cw-05"
    direction: cw
    encoders: "cw-05.csv"
    end: {x_m: 1.0941403524117947, y_m: 0.67124382053349663}
  - id: "ccw-01"
    direction: ccw
    encoders: "ccw-01.csv"
    end: {x_m: -0.59435690524725771, y_m: 0.87279007438795952}
  - id: "ccw-02"
    direction: ccw
    encoders: "ccw-02.csv"
    end: {x_m: -0.59435690524725771, y_m: 0.87279007438795952}
  - id: "ccw-03"
    direction: ccw
    encoders: "ccw-03.csv"
    end: {x_m: -0.59435690524725771, y_m: 0.87279007438795952}
  - id: "ccw-04"
    direction: ccw
    encoders: "ccw-04.csv"
    end: {x_m: -0.59435690524725771, y_m: 0.87279007438795952}
  - id: "ccw-05"
    direction: ccw
    encoders: "ccw-05.csv"
    end: {x_m: -0.59435690524725771, y_m: 0.87279007438795952}
truth: {E_b: 0.98999999999999999, E_d: 0.98999999999999999, diameter_model: avg}
