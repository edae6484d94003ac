#!/usr/bin/python3
"""A numpy twin of odocal's relative-motions estimator (Censi et al. 2013).

Written from the mathematics (CONTRACT, "Relative motions"; docs/methods.md),
not from the C++ code, so that the two check each other:

1. The closed form. Yaw alone: dtheta_k = J21 phi_L + J22 phi_R (+ bias dt
   for a gyro), J21 = -r_L / b, J22 = r_R / b, linear least squares. Then
   the scale and the sensor pose: with J known the base translation is
   b m_k, and S s_k = o_k S gives per interval the two rows
     (R(dtheta_k) - I) l + b m_k - R(psi) t_k = 0
   linear and homogeneous in x = (l_x, l_y, b, cos psi, sin psi); the
   constrained quadratic min x' M x with cos^2 + sin^2 = 1 is solved by
   eliminating (l, b) (Schur complement) and taking the eigenvector of the
   smallest eigenvalue of the reduced 2 x 2 form, signed so that b > 0.
2. Levenberg-Marquardt over (E_b, E_d, E_s, x, y, yaw) (a gyro: E_b, E_d,
   bias, E_s held at 1) with the exact-arc model s = S^-1 o(E) S and its
   analytic Jacobian (all intervals at once), residuals predicted minus
   measured, the yaw wrapped, whitened by a position and a yaw std.
3. Trimming: the noise from the inliers' medians (|e_yaw| / 0.6745,
   |e_p| / 1.1774), then per round, in each group, the intervals whose
   whitened squared error exceeds the 99.9 % chi-square quantile (2 dof
   position, 1 dof yaw), at most the worst 1 % of the inliers per group,
   up to five rounds, each followed by a refit; then the noise re-estimated
   on the inliers (RMS with the free parameters' degrees of freedom), the
   final fit, the noise again, and the covariance (J' J)^-1 on the inliers.

Reads an odocal relative-motions dataset directory (dataset.yaml + motions
CSVs) and prints one JSON line: the estimate, stds, the noise, the outliers
and the median wall time of one estimate over --repeat estimates (from the
loaded arrays on: closed form, trimming, fits, covariance).

Usage: relative_motions.py DATASET_DIR [--repeat N]
       relative_motions.py --self_test   (the Jacobian against differences)
Needs Debian's python3-numpy and python3-yaml.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import yaml

CHI2_POSITION = 13.815510557964274  # -2 ln(0.001): 2 dof, 99.9 %.
CHI2_YAW = 10.827566170662733  # 1 dof, 99.9 %.
TRIM_FRACTION = 0.01
TRIM_ROUNDS = 5
MEDIAN_ABS_PER_STD = 0.6744897501960817  # median |N(0, 1)|
MEDIAN_NORM_PER_STD = math.sqrt(2.0 * math.log(2.0))  # median of a Rayleigh


def load(directory):
    """(nominal diameters D_L, D_R, wheelbase, yaw_only, columns dict)."""
    with open(os.path.join(directory, "dataset.yaml")) as f:
        manifest = yaml.safe_load(f)
    if manifest["experiment"]["type"] != "relative_motions":
        raise SystemExit("%s: not a relative_motions dataset" % directory)
    robot = manifest["robot"]
    d_l = robot.get("wheel_diameter_left_m", robot.get("wheel_diameter_m"))
    d_r = robot.get("wheel_diameter_right_m", robot.get("wheel_diameter_m"))
    parts = []
    for run in manifest["runs"]:
        table = np.genfromtxt(os.path.join(directory, run["motions"]),
                              delimiter=",", names=True, ndmin=1)
        parts.append(table)
    names = parts[0].dtype.names
    yaw_only = "dx_m" not in names
    columns = {name: np.concatenate([p[name] for p in parts]).astype(float)
               for name in names}
    return float(d_l), float(d_r), float(robot["wheelbase_m"]), yaw_only, columns


def wrap(angle):
    return np.remainder(angle + math.pi, 2.0 * math.pi) - math.pi


def arc_terms(theta):
    """f = sin(t)/t, g = (1 - cos t)/t and their derivatives, with the sin
    and cos of t (series below |t| = 1e-3)."""
    sin, cos = np.sin(theta), np.cos(theta)
    small = np.abs(theta) < 1e-3
    t = np.where(small, 1.0, theta)
    inv = 1.0 / t
    f = sin * inv
    g = (1.0 - cos) * inv
    df = (cos - f) * inv
    dg = (sin - g) * inv
    if small.any():
        s = theta[small]
        s2 = s * s
        f[small] = 1.0 - s2 / 6.0 + s2 * s2 / 120.0
        g[small] = s / 2.0 - s * s2 / 24.0
        df[small] = -s / 3.0 + s * s2 / 30.0
        dg[small] = 0.5 - s2 / 8.0 + s2 * s2 / 144.0
    return f, g, df, dg, sin, cos


class Problem:
    """The intervals and the model; p = (E_b, E_d, E_s, x, y, yaw) or, for a
    gyro, (E_b, E_d, bias)."""

    def __init__(self, d_l, d_r, b_n, yaw_only, columns):
        self.r_mean_n = 0.25 * (d_l + d_r)
        self.b_n = b_n
        self.yaw_only = yaw_only
        self.phi_l = columns["left_rad"]
        self.phi_r = columns["right_rad"]
        self.dt = columns["dt_s"]
        self.t_yaw = columns["dyaw_rad"]
        if not yaw_only:
            self.t_x = columns["dx_m"]
            self.t_y = columns["dy_m"]

    def errors(self, p, jacobian=True):
        """Residuals (n x rows, predicted - measured) and, when asked, their
        Jacobian (n x rows x params)."""
        n = self.phi_l.size
        e_b, e_d = p[0], p[1]
        e_s = 1.0 if self.yaw_only else p[2]
        r_l = 2.0 * self.r_mean_n * e_s / (e_d + 1.0)
        r_r = r_l * e_d
        b = e_b * self.b_n
        arc_l, arc_r = r_l * self.phi_l, r_r * self.phi_r
        ds = 0.5 * (arc_l + arc_r)
        dth = (arc_r - arc_l) / b
        if self.yaw_only:
            res = wrap(dth + p[2] * self.dt - self.t_yaw)[:, None]
            if not jacobian:
                return res, None
            # dtheta by E_b, E_d (d r_L / dE_d = -r_L / (E_d + 1),
            # d r_R / dE_d = r_R / (E_d (E_d + 1))) and the bias.
            jac = np.empty((n, 1, 3))
            jac[:, 0, 0] = -dth / e_b
            jac[:, 0, 1] = (arc_r / (e_d * (e_d + 1.0)) + arc_l / (e_d + 1.0)) / b
            jac[:, 0, 2] = self.dt
            return res, jac
        x, y, psi = p[3], p[4], p[5]
        f, g, df, dg, s, c = arc_terms(dth)
        # q = o_p + (R(dtheta) - I) l: the sensor's displacement in the base
        # frame at the start; o_p = ds (f, g) the exact arc (CONVENTIONS §2).
        qx = ds * f + (c - 1.0) * x - s * y
        qy = ds * g + s * x + (c - 1.0) * y
        cp, sp = math.cos(psi), math.sin(psi)
        res = np.empty((n, 3))
        res[:, 0] = cp * qx + sp * qy - self.t_x  # R(-psi) q - t
        res[:, 1] = -sp * qx + cp * qy - self.t_y
        res[:, 2] = wrap(dth - self.t_yaw)
        if not jacobian:
            return res, None
        # ds and dtheta by (E_b, E_d, E_s).
        d_ds = (np.zeros(n),
                0.5 * (arc_r / (e_d * (e_d + 1.0)) - arc_l / (e_d + 1.0)),
                ds / e_s)
        d_dth = (-dth / e_b,
                 (arc_r / (e_d * (e_d + 1.0)) + arc_l / (e_d + 1.0)) / b,
                 dth / e_s)
        qx_th = ds * df - s * x - c * y
        qy_th = ds * dg + c * x - s * y
        jac = np.empty((n, 3, 6))
        for k in range(3):
            dqx = f * d_ds[k] + qx_th * d_dth[k]
            dqy = g * d_ds[k] + qy_th * d_dth[k]
            jac[:, 0, k] = cp * dqx + sp * dqy
            jac[:, 1, k] = -sp * dqx + cp * dqy
            jac[:, 2, k] = d_dth[k]
        jac[:, 0, 3] = cp * (c - 1.0) + sp * s
        jac[:, 1, 3] = -sp * (c - 1.0) + cp * s
        jac[:, 0, 4] = -cp * s + sp * (c - 1.0)
        jac[:, 1, 4] = sp * s + cp * (c - 1.0)
        jac[:, 2, 3:5] = 0.0
        jac[:, 0, 5] = -sp * qx + cp * qy
        jac[:, 1, 5] = -cp * qx - sp * qy
        jac[:, 2, 5] = 0.0
        return res, jac


def closed_form(prob):
    """Censi's closed form: p, or None with the reason."""
    rows = [prob.phi_l, prob.phi_r] + ([prob.dt] if prob.yaw_only else [])
    a = np.stack(rows, 1)
    j, *_ = np.linalg.lstsq(a, prob.t_yaw, rcond=None)
    j21, j22 = j[0], j[1]
    if not (j21 < 0.0 < j22):
        return None, "the yaw gives a negative wheel radius"
    if prob.yaw_only:
        b = 2.0 * prob.r_mean_n / (j22 - j21)  # E_s = 1.
        return np.array([b / prob.b_n, -j22 / j21, j[2]]), ""
    dth = j21 * prob.phi_l + j22 * prob.phi_r
    ds_per_b = 0.5 * (-j21 * prob.phi_l + j22 * prob.phi_r)
    f, g, _, _, s, c = arc_terms(dth)
    tx, ty = prob.t_x, prob.t_y
    row1 = np.stack([c - 1.0, -s, ds_per_b * f, -tx, ty], 1)
    row2 = np.stack([s, c - 1.0, ds_per_b * g, -ty, -tx], 1)
    m = row1.T @ row1 + row2.T @ row2
    m_uu, m_uq, m_qq = m[0:3, 0:3], m[0:3, 3:5], m[3:5, 3:5]
    if np.linalg.cond(m_uu) > 1e12:
        return None, "the translations do not determine the axle and lever arm"
    u_per_q = -np.linalg.solve(m_uu, m_uq)
    reduced = m_qq + m_uq.T @ u_per_q
    _, vectors = np.linalg.eigh(reduced)
    q = vectors[:, 0]
    u = u_per_q @ q
    if u[2] < 0.0:
        q, u = -q, -u
    b = u[2]
    r_l, r_r = -j21 * b, j22 * b
    return np.array([b / prob.b_n, r_r / r_l, 0.5 * (r_l + r_r) / prob.r_mean_n,
                     u[0], u[1], math.atan2(q[1], q[0])]), ""


class Fit:
    def __init__(self, prob, p):
        self.prob = prob
        self.p = p.astype(float)
        self.n = prob.phi_l.size
        self.inlier = np.ones(self.n, bool)
        self.sigma = np.array([1.0, 1.0])  # position m, yaw rad
        self.iterations = 0

    def weights(self):
        if self.prob.yaw_only:
            return np.array([1.0 / self.sigma[1]])
        return np.array([1.0 / self.sigma[0], 1.0 / self.sigma[0], 1.0 / self.sigma[1]])

    def raw(self):
        return self.prob.errors(self.p, jacobian=False)[0]

    def robust_noise(self):
        r = self.raw()[self.inlier]
        self.sigma[1] = max(1e-12, np.median(np.abs(r[:, -1])) / MEDIAN_ABS_PER_STD)
        if not self.prob.yaw_only:
            self.sigma[0] = max(1e-12, np.median(np.hypot(r[:, 0], r[:, 1])) /
                                MEDIAN_NORM_PER_STD)

    def inlier_noise(self):
        r = self.raw()[self.inlier]
        n, rows = r.shape
        dof = n * rows / max(1.0, n * rows - self.p.size)
        self.sigma[1] = max(1e-12, math.sqrt(np.mean(r[:, -1] ** 2) * dof))
        if not self.prob.yaw_only:
            self.sigma[0] = max(1e-12, math.sqrt(
                np.sum(r[:, 0:2] ** 2) / (2.0 * n) * dof))

    def solve(self, tight):
        """Levenberg-Marquardt on the whitened inliers."""
        w = self.weights()
        lam = 1e-4
        tol = 1e-13 if tight else 1e-8

        def whitened(p):
            r, j = self.prob.errors(p)
            return (r * w)[self.inlier], (j * w[None, :, None])[self.inlier]

        r, j = whitened(self.p)
        cost = 0.5 * np.sum(r * r)
        for _ in range(100):
            self.iterations += 1
            jj = j.reshape(-1, self.p.size)
            h = jj.T @ jj
            grad = jj.T @ r.reshape(-1)
            step = np.linalg.solve(h + lam * np.diag(np.diag(h)), -grad)
            p_new = self.p + step
            r_new, j_new = whitened(p_new)
            cost_new = 0.5 * np.sum(r_new * r_new)
            if cost_new < cost:
                converged = (np.max(np.abs(step) / (np.abs(self.p) + 1e-3)) < tol
                             or cost - cost_new < 1e-15 * cost)
                self.p, r, j, cost = p_new, r_new, j_new, cost_new
                lam = max(lam / 10.0, 1e-12)
                if converged:
                    break
            else:
                lam *= 10.0
                if lam > 1e12:
                    break
        return cost

    def trim(self):
        r = self.raw() * self.weights()
        idx = np.flatnonzero(self.inlier)
        cap = max(1, int(TRIM_FRACTION * idx.size))
        drop = set()
        groups = [(r[idx, -1] ** 2, CHI2_YAW)]
        if not self.prob.yaw_only:
            groups.insert(0, (r[idx, 0] ** 2 + r[idx, 1] ** 2, CHI2_POSITION))
        for e2, limit in groups:
            beyond = np.flatnonzero(e2 > limit)
            worst = beyond[np.argsort(-e2[beyond], kind="stable")][:cap]
            drop.update(idx[worst].tolist())
        self.inlier[list(drop)] = False
        return len(drop)

    def covariance(self):
        _, j = self.prob.errors(self.p)
        jj = (j * self.weights()[None, :, None])[self.inlier].reshape(-1, self.p.size)
        return np.linalg.inv(jj.T @ jj)


def estimate(prob):
    start, reason = closed_form(prob)
    if start is None:
        return {"usable": False, "reason": reason}
    fit = Fit(prob, start)
    fit.robust_noise()
    fit.solve(tight=False)
    for _ in range(TRIM_ROUNDS):
        fit.robust_noise()
        if fit.trim() == 0:
            break
        fit.solve(tight=False)
    fit.inlier_noise()
    fit.solve(tight=True)
    fit.inlier_noise()
    std = np.sqrt(np.diag(fit.covariance()))
    p = fit.p
    out = {"usable": True, "E_b": p[0], "E_d": p[1], "E_b_std": std[0],
           "E_d_std": std[1], "closed_form": start.tolist(),
           "num_outliers": int(fit.n - fit.inlier.sum()),
           "yaw_std_rad": fit.sigma[1], "iterations": fit.iterations}
    if prob.yaw_only:
        out.update({"E_s": None, "gyro_bias_rad_s": p[2],
                    "gyro_bias_rad_s_std": std[2]})
    else:
        out.update({"E_s": p[2], "E_s_std": std[2],
                    "position_std_m": fit.sigma[0],
                    "sensor_mount": {"x_m": p[3], "y_m": p[4],
                                     "yaw_rad": float(wrap(p[5])),
                                     "x_m_std": std[3], "y_m_std": std[4],
                                     "yaw_rad_std": std[5]}})
    return out


def self_test():
    """The analytic Jacobian against central differences."""
    rng = np.random.default_rng(3)
    n = 200
    for yaw_only in (False, True):
        cols = {"left_rad": rng.uniform(-3, 3, n), "right_rad": rng.uniform(-3, 3, n),
                "dt_s": rng.uniform(0.5, 1.0, n), "dyaw_rad": rng.uniform(-1, 1, n),
                "dx_m": rng.uniform(-0.3, 0.3, n), "dy_m": rng.uniform(-0.3, 0.3, n)}
        cols["left_rad"][:5] = cols["right_rad"][:5]  # Straights: dtheta = 0 ...
        cols["left_rad"][5:10] = cols["right_rad"][5:10] * 1.0005  # ... and tiny.
        prob = Problem(0.15, 0.152, 0.385, yaw_only, cols)
        p = np.array([1.03, 0.99, 0.01] if yaw_only else
                     [1.03, 0.99, 1.01, 0.12, -0.05, -1.6])
        _, jac = prob.errors(p)
        for k in range(p.size):
            h = 1e-6 * max(1.0, abs(p[k]))
            hi, lo = p.copy(), p.copy()
            hi[k] += h
            lo[k] -= h
            numeric = (wrap(prob.errors(hi)[0] - prob.errors(lo)[0])) / (2.0 * h)
            err = np.max(np.abs(numeric - jac[:, :, k]))
            if not err < 1e-7:  # Central differences: O(h^2) + rounding / h.
                raise SystemExit("self test: d/dp%d off by %g (yaw_only %s)"
                                 % (k, err, yaw_only))
    print("self test: Jacobian matches central differences")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dataset", nargs="?")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--self_test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        self_test()
        return
    if not args.dataset:
        parser.error("DATASET_DIR is required")
    prob = Problem(*load(args.dataset))
    times = []
    for _ in range(max(1, args.repeat)):
        t0 = time.perf_counter()
        out = estimate(prob)
        times.append(time.perf_counter() - t0)
    out["intervals"] = int(prob.phi_l.size)
    out["time_ms_median"] = 1e3 * float(np.median(times))
    print(json.dumps(out, default=float))
    if not out["usable"]:
        sys.exit(4)


if __name__ == "__main__":
    main()
