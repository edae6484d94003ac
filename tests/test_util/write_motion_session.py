#!/usr/bin/python3
"""Writes a relative-motions dataset (dataset.yaml + one motions CSV per run)
of a robot with known errors and a sensor at a known mount.

Written from CONVENTIONS §2-§3 and CONTRACT ("Relative motions") directly
(numpy), not with odocal: per interval the wheels turn by the rotations the
nominal robot needs for a commanded arc (speed v, yaw rate w), the true
robot (avg diameter model with E_s, wheelbase E_b b_n) moves along the exact
arc of those rotations, and the sensor at S = (x, y, yaw) sees
s = S^-1 o S, measured with Gaussian noise; a fraction of the intervals get
a gross error (uniform in +-0.5 m, +-0.5 rad). --yaw_only: a gyro, the yaw
alone, plus bias * dt.

The io tests load its files (tests/io/motion_log_test.cc) to prove the
loader on files odocal did not write, in the layouts a user's script may
produce (--no_t_s, --shuffle_columns, --crlf, --digits).

  /usr/bin/python3 tests/test_util/write_motion_session.py OUT_DIR \\
      --intervals=4000 --position_std_m=0.002 --outlier_fraction=0.05
"""
import argparse
import math
import os

import numpy as np


def true_wheels(args):
    """The true wheel diameters and wheelbase (CONVENTIONS §3, avg model)."""
    d_mean = 0.5 * (args.diameter_left_m + args.diameter_right_m) * args.e_s
    d_left = 2.0 * d_mean / (args.e_d + 1.0)
    return d_left, d_left * args.e_d, args.wheelbase_m * args.e_b


def commanded(args, rng, n):
    """Speeds (m/s) and yaw rates (rad/s) of n intervals of the path kind."""
    v = rng.uniform(0.2, 1.0, n) * args.max_speed_mps
    w = rng.uniform(-1.0, 1.0, n) * args.max_yaw_rate_rad_s
    if args.path == "turns":
        v = np.zeros(n)
        w = np.where(np.abs(w) < 0.2 * args.max_yaw_rate_rad_s,
                     0.2 * args.max_yaw_rate_rad_s, w)
    elif args.path == "straights":
        w = np.zeros(n)
    return v, w


def sensor_motions(args, left_rad, right_rad):
    """s = S^-1 o(E) S per interval: (dx, dy, dyaw) in the sensor frame."""
    d_left, d_right, b = true_wheels(args)
    arc_l = 0.5 * d_left * left_rad
    arc_r = 0.5 * d_right * right_rad
    ds = 0.5 * (arc_l + arc_r)
    dth = (arc_r - arc_l) / b
    half = 0.5 * dth
    sinc = np.where(np.abs(half) < 1e-4, 1.0 - half * half / 6.0,
                    np.sin(half) / np.where(half == 0.0, 1.0, half))
    ox, oy = ds * sinc * np.cos(half), ds * sinc * np.sin(half)
    sx, sy, syaw = args.mount
    # o * S: the sensor's end position in the base frame at the start.
    px = ox + np.cos(dth) * sx - np.sin(dth) * sy - sx
    py = oy + np.sin(dth) * sx + np.cos(dth) * sy - sy
    c, s = math.cos(syaw), math.sin(syaw)
    return c * px + s * py, -s * px + c * py, dth


def run_columns(args, rng, n, t0):
    """The columns of one run, by name."""
    v, w = commanded(args, rng, n)
    dt = args.interval_s * rng.uniform(0.9, 1.1, n)
    b_n = args.wheelbase_m
    left_rad = (v - 0.5 * w * b_n) * dt / (0.5 * args.diameter_left_m)
    right_rad = (v + 0.5 * w * b_n) * dt / (0.5 * args.diameter_right_m)
    dx, dy, dyaw = sensor_motions(args, left_rad, right_rad)
    dx = dx + args.position_std_m * rng.standard_normal(n)
    dy = dy + args.position_std_m * rng.standard_normal(n)
    dyaw = dyaw + args.yaw_std_rad * rng.standard_normal(n)
    if args.yaw_only:
        dyaw = dyaw + args.gyro_bias_rad_s * dt
    gross = rng.uniform(0.0, 1.0, n) < args.outlier_fraction
    k = int(gross.sum())
    dx[gross] += rng.uniform(-0.5, 0.5, k)
    dy[gross] += rng.uniform(-0.5, 0.5, k)
    dyaw[gross] += rng.uniform(-0.5, 0.5, k)
    t = t0 + np.concatenate([[0.0], np.cumsum(dt)[:-1]])
    columns = {"t_s": t, "dt_s": dt, "left_rad": left_rad,
               "right_rad": right_rad, "dx_m": dx, "dy_m": dy,
               "dyaw_rad": dyaw}
    if args.yaw_only:
        del columns["dx_m"], columns["dy_m"]
    if args.no_t_s:
        del columns["t_s"]
    return columns, t0 + float(np.sum(dt))


def write_csv(path, columns, args, rng):
    names = list(columns)
    if args.shuffle_columns:
        names = [names[i] for i in rng.permutation(len(names))]
    end = "\r\n" if args.crlf else "\n"
    form = "%r" if args.digits == 0 else "%%.%dg" % args.digits
    with open(path, "w", newline="") as f:
        f.write(",".join(names) + end)
        for i in range(len(columns[names[0]])):
            f.write(",".join(form % float(columns[c][i]) for c in names) + end)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out")
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--intervals", type=int, default=1000,
                        help="intervals per run")
    parser.add_argument("--interval_s", type=float, default=0.8)
    parser.add_argument("--path", choices=["mixed", "turns", "straights"],
                        default="mixed")
    parser.add_argument("--max_speed_mps", type=float, default=0.3)
    parser.add_argument("--max_yaw_rate_rad_s", type=float, default=0.8)
    parser.add_argument("--diameter_left_m", type=float, default=0.15)
    parser.add_argument("--diameter_right_m", type=float, default=0.15)
    parser.add_argument("--wheelbase_m", type=float, default=0.385)
    parser.add_argument("--e_b", type=float, default=1.02)
    parser.add_argument("--e_d", type=float, default=0.995)
    parser.add_argument("--e_s", type=float, default=1.01)
    parser.add_argument("--mount", type=float, nargs=3,
                        default=[0.12, -0.05, -1.55],
                        metavar=("X_M", "Y_M", "YAW_RAD"))
    parser.add_argument("--position_std_m", type=float, default=0.0)
    parser.add_argument("--yaw_std_rad", type=float, default=0.0)
    parser.add_argument("--outlier_fraction", type=float, default=0.0)
    parser.add_argument("--yaw_only", action="store_true")
    parser.add_argument("--gyro_bias_rad_s", type=float, default=0.0)
    parser.add_argument("--no_t_s", action="store_true")
    parser.add_argument("--t0_s", type=float, default=1735084800.0,
                        help="t_s of the first interval (a Unix time)")
    parser.add_argument("--shuffle_columns", action="store_true")
    parser.add_argument("--crlf", action="store_true")
    parser.add_argument("--digits", type=int, default=0,
                        help="significant digits (0: Python's repr)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    os.makedirs(args.out, exist_ok=True)
    runs = ""
    t0 = args.t0_s
    for r in range(args.runs):
        name = "drive-%02d.csv" % (r + 1)
        columns, t0 = run_columns(args, rng, args.intervals, t0)
        t0 += 5.0  # A pause between the runs.
        write_csv(os.path.join(args.out, name), columns, args, rng)
        runs += "  - id: drive-%02d\n    motions: %s\n" % (r + 1, name)
    if args.diameter_left_m == args.diameter_right_m:
        wheels = "  wheel_diameter_m: %r\n" % args.diameter_left_m
    else:
        wheels = ("  wheel_diameter_left_m: %r\n  wheel_diameter_right_m: %r\n"
                  % (args.diameter_left_m, args.diameter_right_m))
    truth = "truth:\n  E_b: %r\n  E_d: %r\n  E_s: %r\n" % (
        args.e_b, args.e_d, args.e_s)
    truth += "  sensor_mount: {x_m: %r, y_m: %r, yaw_rad: %r}\n" % tuple(
        args.mount)
    if args.yaw_only:
        truth += "  gyro_bias_rad_s: %r\n" % args.gyro_bias_rad_s
    with open(os.path.join(args.out, "dataset.yaml"), "w") as f:
        f.write("format: odocal/1\nname: motion-session\nrobot:\n" + wheels +
                "  wheelbase_m: %r\nexperiment:\n  type: relative_motions\n"
                "runs:\n" % args.wheelbase_m + runs + truth)


if __name__ == "__main__":
    main()
