#!/usr/bin/python3
"""Reference implementation of odocal's end-pose refinement in Python/scipy.

The same least squares as BM_RefineSquare (docs/performance.md): every run's
full encoder log integrated with the exact-arc model of CONVENTIONS §2 under
candidate (E_b, E_d) (avg diameter model, E_s = 1), minus the measured end
position, whitened by the dataset's position std; started from the
umbmark_xy closed form (CONVENTIONS §5), bounded by the box
E_b in [0.8, 1.25], E_d in [0.9, 1.1]; scipy.optimize.least_squares (trust
region reflective, 2-point numeric Jacobian), tolerances 1e-14.

Independent of the C++ code: it reads an odocal dataset directory (written by
`odocal simulate`) and prints one JSON line with the estimate, the cost and
the median wall time of one solve over --repeat solves.

Usage: refine_square.py DATASET_DIR [--repeat N]
Needs Debian's python3-numpy, python3-scipy, python3-yaml (scripts/bench).
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import yaml
from scipy.optimize import least_squares


def load(path):
    with open(os.path.join(path, "dataset.yaml")) as f:
        meta = yaml.safe_load(f)
    robot = meta["robot"]
    d = robot.get("wheel_diameter_m")
    d_left = robot.get("wheel_diameter_left_m", d)
    d_right = robot.get("wheel_diameter_right_m", d)
    runs = []
    for run in meta["runs"]:
        counts = np.loadtxt(os.path.join(path, run["encoders"]), delimiter=",",
                            skiprows=1)
        increments = np.diff(counts[:, 1:3], axis=0)
        end = run["end"]
        runs.append((run["direction"], increments,
                     np.array([end["x_m"], end["y_m"]])))
    std = meta.get("measurement", {}).get("position_std_m", 1.0) or 1.0
    return dict(d_a=0.5 * (d_left + d_right), b=robot["wheelbase_m"],
                cpr=float(robot["counts_per_rev"]),
                side=float(meta["experiment"]["side_m"]), runs=runs, std=std,
                d_left=d_left, d_right=d_right)


def end_position(inc, k_left, k_right, b):
    """Exact-arc integration of one log (vectorised): final (x, y)."""
    d_l = k_left * inc[:, 0]
    d_r = k_right * inc[:, 1]
    ds = 0.5 * (d_l + d_r)
    dtheta = (d_r - d_l) / b
    theta = np.concatenate(([0.0], np.cumsum(dtheta)[:-1]))
    half = 0.5 * dtheta
    small = np.abs(half) < 1e-4
    sinc = np.where(small, 1.0 - half * half / 6.0,
                    np.sin(half) / np.where(small, 1.0, half))
    chord = ds * sinc
    mid = theta + half
    return np.array([np.sum(chord * np.cos(mid)), np.sum(chord * np.sin(mid))])


def scales(data, e_b, e_d):
    m = math.pi * data["d_a"] / data["cpr"]
    k_left = m * 2.0 / (e_d + 1.0)
    return k_left, k_left * e_d, e_b * data["b"]


def residuals(p, data):
    k_l, k_r, b = scales(data, p[0], p[1])
    out = []
    for _, inc, end in data["runs"]:
        out.append((end_position(inc, k_l, k_r, b) - end) / data["std"])
    return np.concatenate(out)


def umbmark_xy_start(data):
    """CONVENTIONS §4-5: return errors with nominal odometry, mean of the
    x and y forms' alpha and beta."""
    m = math.pi / data["cpr"]
    k_l, k_r, b = m * data["d_left"], m * data["d_right"], data["b"]
    eps = {"cw": [], "ccw": []}
    for direction, inc, end in data["runs"]:
        eps[direction].append(end - end_position(inc, k_l, k_r, b))
    cw, ccw = np.mean(eps["cw"], axis=0), np.mean(eps["ccw"], axis=0)
    L = data["side"]
    alpha = 0.5 * ((cw[0] + ccw[0]) / (-4 * L) + (cw[1] - ccw[1]) / (-4 * L))
    beta = 0.5 * ((cw[0] - ccw[0]) / (-4 * L) + (cw[1] + ccw[1]) / (-4 * L))
    if beta == 0.0:
        e_d = 1.0
    else:
        r = (L / 2) / math.sin(beta / 2)
        e_d = (r + b / 2) / (r - b / 2)
    e_b = (math.pi / 2) / (math.pi / 2 - alpha)
    return np.array([e_b, e_d])


def solve(data):
    start = umbmark_xy_start(data)
    start = np.clip(start, [0.8, 0.9], [1.25, 1.1])
    return least_squares(residuals, start, args=(data,), method="trf",
                         bounds=([0.8, 0.9], [1.25, 1.1]), xtol=1e-14,
                         ftol=1e-14, gtol=1e-14)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dataset")
    parser.add_argument("--repeat", type=int, default=30)
    args = parser.parse_args()
    data = load(args.dataset)
    times = []
    result = None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        result = solve(data)
        times.append(time.perf_counter() - t0)
    print(json.dumps({
        "E_b": result.x[0], "E_d": result.x[1], "final_cost": result.cost,
        "nfev": int(result.nfev), "median_s": float(np.median(times)),
        "repeat": args.repeat}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
