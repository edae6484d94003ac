#!/usr/bin/python3
"""Reference implementations of odocal's end-pose refinement in Python.

The same least squares as BM_RefineSquare and BM_RefineJittered
(docs/performance.md): every run's full encoder log integrated with the
exact-arc model of CONVENTIONS §2 under candidate (E_b, E_d) (avg diameter
model, E_s = 1), minus the measured end position, whitened by the dataset's
position std; started from the umbmark_xy closed form (CONVENTIONS §5),
bounded by the box E_b in [0.8, 1.25], E_d in [0.9, 1.1].

Solvers (--solver):
  scipy           scipy.optimize.least_squares (trust region reflective,
                  2-point numeric Jacobian), tolerances 1e-14.
  scipy_analytic  the same with the analytic Jacobian (one pass gives the
                  residuals and the Jacobian; memoised per point).
  numpy_lm        the fastest numpy version found: Levenberg-Marquardt on the
                  2 x 2 normal equations, one vectorised pass (all runs at
                  once, residuals and analytic Jacobian together) per point;
                  stops on a relative step below 1e-12 as Ceres does, or by
                  odocal's extrapolation rule (docs/refinement.md,
                  "Stopping"), whichever comes first.
  numpy_global    the twin of odocal's default (--start=global): numpy_lm,
                  the grid screen of global_screen.py, numpy_lm again from
                  the grid's lowest minima; the lowest cost wins.
The vectorised pass: with per-run cumulative counts the heading before each
sample is linear in the counts, so it needs no scan per point:
  phi_i = (k_R (R_<i + r_i / 2) - k_L (L_<i + l_i / 2)) / b   (mid heading)
  p_end = sum_i ds_i sinc(h_i) (cos phi_i, sin phi_i),  h_i = dtheta_i / 2
  d phi / dE_b = -phi / E_b,  d phi / dE_d = (k_R' R_mid - k_L' L_mid) / b.

--jitter_seed N adds -1, 0 or +1 count (SplitMix64 stream mod 3, minus 1) to
every reading after the first, left then right, sample by sample, run by
run: bit for bit the JitterReadings of benchmarks/refinement_benchmark.cc.

Independent of the C++ code: it reads an odocal dataset directory (written by
`odocal simulate`) and prints one JSON line with the estimate, the cost, the
passes (integrations of every run) of the last solve and the median wall time
of one solve over --repeat solves. The closed-form start is computed once,
outside the timing, as BM_RefineJittered computes odocal's; everything else a
solve needs is timed, from the runs' readings on (their increments and the
arrays of VectorisedPass, as odocal's BuildTerms and IndexLogs are timed).

Usage: refine_square.py DATASET_DIR [--repeat N] [--solver S]
                        [--jitter_seed N]
Needs Debian's python3-numpy, python3-scipy, python3-yaml (scripts/bench).
"""
import argparse
import ctypes
import json
import math
import os
import sys
import time

import numpy as np
import yaml
from scipy.optimize import least_squares

import global_screen


GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def splitmix64(seed, n):
    """The first n outputs of SplitMix64 from 'seed' (uint64 arithmetic)."""
    z = np.uint64(seed) + GOLDEN * np.arange(1, n + 1, dtype=np.uint64)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def jitter_readings(readings, seed):
    """JitterReadings of refinement_benchmark.cc: 'readings' is the list of
    every run's (n, 2) integer counts, jittered in place from row 1 on."""
    draws = sum(2 * (len(r) - 1) for r in readings)
    jitter = (splitmix64(seed, draws) % np.uint64(3)).astype(np.int64) - 1
    used = 0
    for r in readings:
        k = 2 * (len(r) - 1)
        r[1:] += jitter[used:used + k].reshape(-1, 2)
        used += k


def load(path, jitter_seed=None):
    with open(os.path.join(path, "dataset.yaml")) as f:
        meta = yaml.safe_load(f)
    robot = meta["robot"]
    d = robot.get("wheel_diameter_m")
    d_left = robot.get("wheel_diameter_left_m", d)
    d_right = robot.get("wheel_diameter_right_m", d)
    readings = [np.loadtxt(os.path.join(path, run["encoders"]), delimiter=",",
                           skiprows=1)[:, 1:3].astype(np.int64)
                for run in meta["runs"]]
    if jitter_seed is not None:
        jitter_readings(readings, jitter_seed)
    runs = []
    for run, counts in zip(meta["runs"], readings):
        increments = np.diff(counts, axis=0).astype(np.float64)
        end = run["end"]
        runs.append((run["direction"], increments,
                     np.array([end["x_m"], end["y_m"]])))
    std = meta.get("measurement", {}).get("position_std_m", 1.0) or 1.0
    return dict(d_a=0.5 * (d_left + d_right), b=robot["wheelbase_m"],
                cpr=float(robot["counts_per_rev"]),
                side=float(meta["experiment"]["side_m"]), runs=runs, std=std,
                readings=readings,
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


LOWER = np.array([0.8, 0.9])
UPPER = np.array([1.25, 1.1])


class VectorisedPass:
    """Residuals and their analytic Jacobian for all runs in one pass."""

    def __init__(self, data):
        # From the readings, as odocal::RefineCalibration starts from the
        # dataset's counts (its BuildTerms is timed).
        incs = [np.diff(counts, axis=0) for counts in data["readings"]]
        self.starts = np.cumsum([0] + [len(i) for i in incs[:-1]])
        inc = np.concatenate(incs).astype(np.float64)
        self.left, self.right = inc[:, 0].copy(), inc[:, 1].copy()
        # Counts before each sample plus half of it, per run (mid heading).
        self.samples = global_screen.Arcs(self.left, self.right, self.starts)
        self.left_mid = self.samples.left_mid
        self.right_mid = self.samples.right_mid
        self.ends = np.concatenate([end for _, _, end in data["runs"]])
        # The parts of a step that depend on its increment alone, once per
        # distinct increment (jittered 4 m square: 91 of 8640 samples).
        (self.distinct_left, self.distinct_right), self.index = \
            global_screen.distinct_increments(self.left, self.right)
        self.data = data
        self.passes = 0

    def __call__(self, p):
        """Whitened residuals (x, y per run) and their Jacobian (2 columns)."""
        self.passes += 1
        e_b, e_d = p
        k_l, k_r, b = scales(self.data, e_b, e_d)
        dk_l, dk_r = -k_l / (e_d + 1.0), k_r / (e_d * (e_d + 1.0))
        l, r = self.distinct_left, self.distinct_right
        ds = 0.5 * (k_r * r + k_l * l)
        half = (0.5 / b) * (k_r * r - k_l * l)
        phi = (k_r * self.right_mid - k_l * self.left_mid) / b
        sin_h, cos_h = np.sin(half), np.cos(half)
        small = np.abs(half) < 1e-4
        safe = np.where(small, 1.0, half)
        h2 = half * half
        sinc = np.where(small, 1.0 - h2 / 6.0 + h2 * h2 / 120.0, sin_h / safe)
        dsinc = np.where(small, half * (h2 / 30.0 - 1.0 / 3.0),
                         (cos_h - sinc) / safe)
        # E_b: ds fixed, d half = -half / E_b, d phi = -phi / E_b.
        # E_d: through the wheel scales.
        dds_d = 0.5 * (dk_r * r + dk_l * l)
        dhalf_d = (0.5 / b) * (dk_r * r - dk_l * l)
        chord, dchord_b, dchord_d = (np.take(a, self.index) for a in (
            ds * sinc, ds * dsinc * (-half / e_b),
            dds_d * sinc + ds * dsinc * dhalf_d))
        c, s = np.cos(phi), np.sin(phi)
        cc, cs = chord * c, chord * s
        dphi_b = -phi / e_b
        dphi_d = (dk_r * self.right_mid - dk_l * self.left_mid) / b
        sums = np.add.reduceat(np.stack([
            cc, cs,
            dchord_b * c - cs * dphi_b, dchord_b * s + cc * dphi_b,
            dchord_d * c - cs * dphi_d, dchord_d * s + cc * dphi_d]),
            self.starts, axis=1) / self.data["std"]
        res = sums[0:2].T.ravel() - self.ends / self.data["std"]
        jac = np.empty((res.size, 2))
        jac[:, 0] = sums[2:4].T.ravel()
        jac[:, 1] = sums[4:6].T.ravel()
        return res, jac


def solve_scipy(data, start):
    result = least_squares(residuals, start, args=(data,), method="trf",
                           bounds=(LOWER, UPPER), xtol=1e-14, ftol=1e-14,
                           gtol=1e-14)
    # 2-point differences: one pass per parameter per Jacobian.
    return (result.x, result.cost, int(result.nfev + 2 * result.njev),
            standard_deviations(result.jac))


def solve_scipy_analytic(data, start):
    evaluate = VectorisedPass(data)
    memo = {}

    def both(p):
        key = p.tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = evaluate(p)
        return memo[key]

    result = least_squares(lambda p: both(p)[0], start,
                           jac=lambda p: both(p)[1], method="trf",
                           bounds=(LOWER, UPPER), xtol=1e-14, ftol=1e-14,
                           gtol=1e-14)
    return (result.x, result.cost, evaluate.passes,
            standard_deviations(result.jac))


def levenberg_marquardt(evaluate, x):
    """Levenberg-Marquardt on the 2 x 2 normal equations from x (in the box):
    the minimum's (x, cost, Jacobian). Stops as odocal does (docs/refinement.md,
    "Stopping"): on Ceres' parameter tolerance (1e-12 relative step), on a
    cost change at the rounding of a sum of 20 squares (1e-14 relative), or
    when three accepted model steps in a row contract (q <= 1/2) and twice
    the extrapolated distance q s / (1 - q) is within 1e-9 |x_start|."""
    r, jac = evaluate(x)
    cost = 0.5 * r @ r
    x_norm = np.linalg.norm(x)
    damping = 0.0  # Gauss-Newton steps; Marquardt damping after a failure.
    steps = []  # The accepted model steps in a row.
    for _ in range(100):
        a, g = jac.T @ jac, jac.T @ r
        step = np.linalg.solve(a + damping * np.diag(np.diag(a)), -g)
        candidate = np.clip(x + step, LOWER, UPPER)
        r_new, jac_new = evaluate(candidate)
        cost_new = 0.5 * r_new @ r_new
        s = np.linalg.norm(candidate - x)
        converged = (s <= 1e-12 * np.linalg.norm(x)
                     or abs(cost_new - cost) <= 1e-14 * cost)
        if cost_new < cost:
            d = candidate - x
            predicted = -(g @ d + 0.5 * d @ a @ d)
            steps = steps + [s] if cost - cost_new >= 0.5 * predicted else []
            x, r, jac, cost = candidate, r_new, jac_new, cost_new
            damping *= 0.1
            if len(steps) >= 3:
                q = max(steps[-1] / steps[-2], steps[-2] / steps[-3])
                converged |= (q <= 0.5
                              and 2 * q * s / (1 - q) <= 1e-9 * x_norm)
        else:
            damping = max(10.0 * damping, 1e-6)
            steps = []
        if converged:
            break
    return x, cost, jac


def standard_deviations(jac):
    """The std of E_b, E_d from (J^T J)^-1 (residuals whitened by the
    known position std), as odocal reports beside the estimate."""
    return np.sqrt(np.diag(np.linalg.inv(jac.T @ jac)))


def solve_numpy_lm(data, start):
    evaluate = VectorisedPass(data)
    x, cost, jac = levenberg_marquardt(evaluate, start)
    return x, cost, evaluate.passes, standard_deviations(jac)


def solve_numpy_global(data, start):
    """The twin of odocal's default (--start=global): numpy_lm from the
    closed form, the grid screen of global_screen.py, numpy_lm from the
    lowest grid minima (at most 3) not within 1.5 cells of a minimum already
    found; the lowest cost wins."""
    evaluate = VectorisedPass(data)
    samples = evaluate.samples
    minima = [levenberg_marquardt(evaluate, start)]
    e_b, e_d = start
    k_l, k_r, b = scales(data, e_b, e_d)
    dk_l, dk_r = -k_l / (e_d + 1.0), k_r / (e_d * (e_d + 1.0))
    per_e_b, per_e_d = global_screen.heading_sensitivities(
        samples, k_l, k_r, dk_l, dk_r, b, e_b)
    n_b = global_screen.grid_points(UPPER[0] - LOWER[0], per_e_b)
    n_d = global_screen.grid_points(UPPER[1] - LOWER[1], per_e_d)
    exact_passes = 0
    if n_b > 2 or n_d > 2:
        axis_b = global_screen.grid_axis(LOWER[0], UPPER[0], n_b)
        axis_d = global_screen.grid_axis(LOWER[1], UPPER[1], n_d)
        grid_b, grid_d = (a.ravel() for a in np.meshgrid(axis_b, axis_d,
                                                          indexing="ij"))
        merged, factor = global_screen.merge_arcs(
            samples, global_screen.MAX_ARC_ERROR_M
            / global_screen.bound_scale(*scales(data, 1.0, 1.0), 1.0))
        k_l, k_r, b = scales(data, grid_b, grid_d)
        ends = evaluate.ends.reshape(-1, 2)
        r, costs = global_screen.run_costs(
            merged.end_positions(k_l, k_r, b), ends, data["std"])
        # Whitened position error bound per point and run, and the cost's.
        delta = global_screen.bound_scale(k_l, k_r, b, grid_d)[:, None] \
            * factor / data["std"]
        r_xy = np.hypot(r[:, :, 0], r[:, :, 1])
        bound = np.sum(0.5 * (2.0 * r_xy * delta + delta * delta)
                       + global_screen.ROUNDING_SLACK * (1.0 + costs), axis=1)

        def exact(points):
            at = np.array([(axis_b[i], axis_d[j]) for i, j in points])
            costs = np.sum(global_screen.run_costs(samples.end_positions(
                *scales(data, at[:, 0], at[:, 1])), ends, data["std"])[1],
                axis=1)
            return np.where(np.isfinite(costs), costs, np.nan)

        step = np.array([(UPPER[0] - LOWER[0]) / max(n_b - 1, 1),
                         (UPPER[1] - LOWER[1]) / max(n_d - 1, 1)])
        # Points near the first answer are not examined: no solve would
        # start from them.
        near = global_screen.near_any(minima, grid_b, grid_d, step)
        grid, exact_passes = global_screen.grid_minima(
            np.sum(costs, axis=1).reshape(n_b, n_d),
            bound.reshape(n_b, n_d), exact, near.reshape(n_b, n_d))
        solved = 0
        for i, j, _ in grid:
            if solved >= 3:
                break
            if global_screen.near_any(minima, axis_b[i], axis_d[j], step):
                continue
            found = levenberg_marquardt(evaluate, np.array([axis_b[i],
                                                            axis_d[j]]))
            solved += 1
            if not any(np.all(np.abs(m[0] - found[0]) <= 1e-6)
                       for m in minima):
                minima.append(found)
    x, cost, jac = min(minima, key=lambda m: m[1])
    return x, cost, evaluate.passes + exact_passes, standard_deviations(jac)


SOLVERS = {"scipy": solve_scipy, "scipy_analytic": solve_scipy_analytic,
           "numpy_lm": solve_numpy_lm,
           "numpy_global": solve_numpy_global}


def keep_freed_memory():
    """Stops glibc from returning freed heap to the kernel (and from mapping
    arrays above 128 KiB afresh): every numpy temporary of a pass would
    otherwise fault its pages in again, which on this VM cost ~10x the pass
    (measured 5.4 ms against 0.6 ms CPU per pass)."""
    libc = ctypes.CDLL("libc.so.6")
    m_trim_threshold, m_mmap_threshold = -1, -3  # malloc.h.
    libc.mallopt(m_trim_threshold, 1 << 30)
    libc.mallopt(m_mmap_threshold, 1 << 26)


def main():
    keep_freed_memory()
    parser = argparse.ArgumentParser()
    parser.add_argument("dataset")
    parser.add_argument("--repeat", type=int, default=30)
    parser.add_argument("--solver", choices=sorted(SOLVERS), default="scipy")
    parser.add_argument("--jitter_seed", type=int, default=None)
    args = parser.parse_args()
    data = load(args.dataset, args.jitter_seed)
    solve = SOLVERS[args.solver]
    times, cpu_times = [], []
    x, cost, passes, std = None, None, None, None
    # The closed-form start is an input of the timed solve, as of
    # odocal::RefineCalibration in BM_RefineJittered.
    start = np.clip(umbmark_xy_start(data), LOWER, UPPER)
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        x, cost, passes, std = solve(data, start)
        times.append(time.perf_counter() - t0)
        cpu_times.append(time.process_time() - c0)
    print(json.dumps({
        "solver": args.solver, "E_b": x[0], "E_d": x[1],
        "std_E_b": std[0], "std_E_d": std[1],
        "final_cost": float(cost), "passes": passes,
        "median_s": float(np.median(times)),
        "median_cpu_s": float(np.median(cpu_times)), "repeat": args.repeat}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
