#!/usr/bin/python3
"""Writes a rest-free trajectory dataset (dataset.yaml + CSVs) of figure-8s
whose ground truth is a sensor mounted at a known pose, on its own clock.

Written from CONVENTIONS §2 directly (numpy), not with odocal: each wheel
sample is an exact arc of the true wheel arcs, and the truth's pose is
T_w_b(t) * S, stamped t + clock_offset_s. Used by docs/performance.md
("A long trajectory") to time `odocal calibrate` on a 1 h, 50 Hz session:

  /usr/bin/python3 tests/test_util/write_trajectory_session.py OUT_DIR \
      --hours=1 --rate_hz=50
"""
import argparse
import math
import os

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out")
    parser.add_argument("--hours", type=float, default=1.0)
    parser.add_argument("--rate_hz", type=float, default=50.0)
    parser.add_argument("--e_b", type=float, default=1.03)
    parser.add_argument("--e_d", type=float, default=0.995)
    parser.add_argument("--e_s", type=float, default=1.01)
    parser.add_argument("--mount", type=float, nargs=3,
                        default=[0.1, -0.05, 2.5], metavar=("X_M", "Y_M", "YAW_RAD"))
    parser.add_argument("--clock_offset_s", type=float, default=1.4)
    parser.add_argument("--slip_std", type=float, default=0.01)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    d_nominal, b_nominal, cpr = 0.15, 0.385, 10000.0
    rng = np.random.default_rng(args.seed)
    n = int(round(args.hours * 3600.0 * args.rate_hz))
    dt = 1.0 / args.rate_hz
    # Wheel rates: a figure-8 of 8 s straights and 35 s arcs at 0.2 m/s.
    t = np.arange(n) * dt
    phase = np.mod(t, 86.0)
    speed_l = np.full(n, 0.2)
    speed_r = np.full(n, 0.2)
    left_arc = (phase >= 8.0) & (phase < 43.0)
    right_arc = phase >= 51.0
    speed_l[left_arc], speed_r[left_arc] = 0.14, 0.26
    speed_l[right_arc], speed_r[right_arc] = 0.26, 0.14
    m_per_count = math.pi * d_nominal / cpr
    dl_counts = np.round(speed_l * dt / m_per_count)
    dr_counts = np.round(speed_r * dt / m_per_count)
    # The true robot (avg diameter model, CONVENTIONS §3).
    d_mean = d_nominal * args.e_s
    d_left = 2.0 * d_mean / (args.e_d + 1.0)
    d_right = d_left * args.e_d
    b_true = b_nominal * args.e_b
    dl = dl_counts * math.pi * d_left / cpr * (1 + args.slip_std * rng.standard_normal(n))
    dr = dr_counts * math.pi * d_right / cpr * (1 + args.slip_std * rng.standard_normal(n))
    ds = 0.5 * (dl + dr)
    dth = (dr - dl) / b_true
    theta0 = np.concatenate([[0.0], np.cumsum(dth)[:-1]])
    half = 0.5 * dth
    sinc = np.where(np.abs(half) < 1e-4, 1.0 - half * half / 6.0,
                    np.sin(half) / np.where(half == 0.0, 1.0, half))
    x = np.concatenate([[0.0], np.cumsum(ds * sinc * np.cos(theta0 + half))])
    y = np.concatenate([[0.0], np.cumsum(ds * sinc * np.sin(theta0 + half))])
    yaw = np.concatenate([[0.0], np.cumsum(dth)])
    sx, sy, syaw = args.mount
    gx = x + np.cos(yaw) * sx - np.sin(yaw) * sy
    gy = y + np.sin(yaw) * sx + np.cos(yaw) * sy
    gyaw = np.remainder(yaw + syaw + math.pi, 2.0 * math.pi) - math.pi
    times = np.arange(n + 1) * dt
    left = np.concatenate([[0], np.cumsum(dl_counts)]).astype(np.int64)
    right = np.concatenate([[0], np.cumsum(dr_counts)]).astype(np.int64)

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "session.csv"), "w") as f:
        f.write("t_s,left_ticks,right_ticks\n")
        for row in zip(times, left, right):
            f.write("%.6f,%d,%d\n" % row)
    with open(os.path.join(args.out, "session-gt.csv"), "w") as f:
        f.write("t_s,x_m,y_m,yaw_rad\n")
        for row in zip(times + args.clock_offset_s, gx, gy, gyaw):
            f.write("%.6f,%.9f,%.9f,%.9f\n" % row)
    with open(os.path.join(args.out, "dataset.yaml"), "w") as f:
        f.write("format: odocal/1\nname: trajectory-session\n"
                "robot:\n  counts_per_rev: %g\n  wheel_diameter_m: %g\n"
                "  wheelbase_m: %g\nexperiment:\n  type: trajectories\n"
                "runs:\n  - id: session\n    encoders: session.csv\n"
                "    ground_truth: session-gt.csv\n"
                "truth: {E_b: %r, E_d: %r}\n"
                % (cpr, d_nominal, b_nominal, args.e_b, args.e_d))


if __name__ == "__main__":
    main()
