#!/usr/bin/env python3
"""Independent cross-check of the odocal binary against CONVENTIONS.md.

Written from the text of ../shared/spec/CONVENTIONS.md (sections 2-5 and 7)
and CONTRACT.md only, not from odocal's C++ sources, in pure Python 3
standard library (no numpy), so that it is a second implementation of the
mathematics and not a copy of it. It drives the binary from the outside:

  1. simulator: `odocal simulate` without noise, every count of every sample,
     every time stamp and every measured end pose against this file's own
     controller (section 7) and exact-arc integration with the true
     parameters (sections 2, 3, 4);
  2. closed forms: the six forms of section 5 from this file's own return
     errors against `odocal calibrate --json`;
  3. OptiOdom: the UMBmark x form computed here from the raw recordings,
     and odocal's, against the authors' published b, D_R, D_L;
  4. refinement: noise-free data, `refined` must return the truth.

Prints one line per check and a final line `N passed, M failed`; exits 1 on
any failure (2 on a usage error). See docs/testing.md.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

# --- Tolerances (named and justified) --------------------------------------

# Simulated end poses vs this file's integration with the true parameters.
# Both integrate identical integer ticks with the same closed-form arc step;
# the only differences are floating-point evaluation order, ~1e-16 relative
# per step over at most a few thousand steps on squares up to 12 m:
# ~1e-12 m. 1e-9 m (the brief's figure) leaves three orders of margin and is
# still a million times below any modelling difference (one count of a
# 0.084 m wheel with 2796.8 counts/rev is 9.4e-5 m).
kEndPositionTolerance_m = 1e-9
kEndYawTolerance_rad = 1e-9

# Time stamps: t[k] = k * dt; a writer that accumulates t += dt instead
# differs by ~k ulps (1e-13 s for a few thousand samples), so 1e-9 s does not
# hide a wrong dt (a wrong dt shows up as >= 1e-3 s).
kTimeTolerance_s = 1e-9

# Closed forms. E_b, E_d and alpha, beta are O(1) and O(1e-2) numbers
# computed by about twenty floating-point operations from return errors that
# both sides compute to ~1e-12 m (above); dividing by 4L >= 1.2 m keeps that
# at ~1e-12 in alpha/beta, and E_d = (R + b/2)/(R - b/2) with
# R = (L/2)/sin(beta/2) has condition number ~1 in beta. So an absolute
# 1e-9 (relative 1e-9, since the ratios are ~1) is loose by 1e3 for round-off
# and tight by 1e5 against any formula difference (a sign, a factor 2, the
# coupled term, x vs y form all change E_b or E_d by >= 1e-5 here).
kClosedFormTolerance = 1e-9
# Return errors themselves, m (same argument as kEndPositionTolerance_m).
kReturnErrorTolerance_m = 1e-9
# Calibrated lengths derived from E_b, E_d: b = E_b b_n, D = f(E_d) D_a with
# b_n, D_a <= 0.5 m: 1e-9 relative -> 5e-10 m.
kCalibratedLengthTolerance_m = 1e-9

# OptiOdom published results are printed with 6 decimals (rounding error
# <= 5e-7 m); the project's requirement (datasets/optiodom/README.md) is
# agreement to 1e-6 m.
kPublishedTolerance_m = 1e-6

# Refinement on noise-free data: the spec (section 8) measures < 1e-12; the
# brief asks 1e-8 (Ceres' default function/parameter tolerances stop around
# 1e-10 relative, so 1e-8 is the honest bound for a converged solve).
kRefinedTolerance = 1e-8


# --- Small utilities --------------------------------------------------------

def llround(x):
  """std::llround: nearest integer, halves away from zero (exact)."""
  if x >= 0.0:
    f = math.floor(x)
    return int(f) + (1 if x - f >= 0.5 else 0)  # x - floor(x) is exact
  f = math.floor(-x)
  return -(int(f) + (1 if -x - f >= 0.5 else 0))


def sinc(u):
  """sin(u)/u, Taylor series for |u| < 1e-4 (CONVENTIONS section 2)."""
  if abs(u) < 1e-4:
    u2 = u * u
    return 1.0 - u2 / 6.0 + u2 * u2 / 120.0
  return math.sin(u) / u


def wrap(a):
  """Angle into [-pi, pi)."""
  return (a + math.pi) % (2.0 * math.pi) - math.pi


def integrate(ticks, d_left_m, d_right_m, b_m, cpr):
  """Exact-arc odometry (section 2) over cumulative (left, right) ticks."""
  x = y = th = 0.0
  for k in range(1, len(ticks)):
    dl = math.pi * d_left_m * (ticks[k][0] - ticks[k - 1][0]) / cpr
    dr = math.pi * d_right_m * (ticks[k][1] - ticks[k - 1][1]) / cpr
    ds = 0.5 * (dr + dl)
    dth = (dr - dl) / b_m
    s = ds * sinc(0.5 * dth)
    x += s * math.cos(th + 0.5 * dth)
    y += s * math.sin(th + 0.5 * dth)
    th += dth
  return x, y, th


def true_diameters(model, e_d, e_s, d_left_n, d_right_n):
  """Actual (D_L, D_R) from E_d under a diameter model (section 3)."""
  if model == "avg":
    d_a = e_s * 0.5 * (d_left_n + d_right_n)
    return 2.0 * d_a / (e_d + 1.0), 2.0 * d_a / (1.0 / e_d + 1.0)
  if model == "left":
    return d_left_n, e_d * d_left_n
  if model == "right":
    return d_right_n / e_d, d_right_n
  raise ValueError(model)


def commanded_ticks(direction, side_m, b_c, d_left_c, d_right_c, cpr,
                    speed_mps, dt_s):
  """Section 7: the controller's samples (t_s, left, right) of one square."""
  phi = -0.5 * math.pi if direction == "cw" else 0.5 * math.pi
  segments = []
  for _ in range(4):
    segments.append((side_m, side_m))
    segments.append((-phi * b_c / 2.0, phi * b_c / 2.0))
  target_l = target_r = 0.0
  n_prev_l = n_prev_r = 0
  ticks = [(0, 0)]
  for arc_l, arc_r in segments:
    target_l += arc_l * cpr / (math.pi * d_left_c)
    target_r += arc_r * cpr / (math.pi * d_right_c)
    n_l, n_r = llround(target_l), llround(target_r)
    duration_s = max(abs(arc_l), abs(arc_r)) / speed_mps
    k_samples = max(1, math.ceil(duration_s / dt_s - 1e-9))
    for k in range(1, k_samples + 1):
      ticks.append((n_prev_l + llround(float(n_l - n_prev_l) * k / k_samples),
                    n_prev_r + llround(float(n_r - n_prev_r) * k / k_samples)))
    n_prev_l, n_prev_r = n_l, n_r
  times = [k * dt_s for k in range(len(ticks))]
  return times, ticks


def e_from_alpha_beta(alpha, beta, side_m, b_n):
  """Section 5: E_b from alpha, E_d from beta (beta = 0 -> E_d = 1)."""
  e_b = (math.pi / 2.0) / (math.pi / 2.0 - alpha)
  if beta == 0.0:
    return e_b, 1.0
  r = (side_m / 2.0) / math.sin(beta / 2.0)
  return e_b, (r + b_n / 2.0) / (r - b_n / 2.0)


def closed_forms(eps, side_m, b_n):
  """All six forms of section 5 -> {method: (alpha, beta, E_b, E_d)}."""
  x_cw, y_cw = eps["cw"]
  x_ccw, y_ccw = eps["ccw"]
  l4 = -4.0 * side_m
  coupling = math.pi * b_n / (16.0 * side_m * side_m)
  a_x, b_x = (x_cw + x_ccw) / l4, (x_cw - x_ccw) / l4
  a_y, b_y = (y_cw - y_ccw) / l4, (y_cw + y_ccw) / l4
  ca_x = a_x + coupling * (x_cw - x_ccw)
  ca_y = a_y + coupling * (y_cw + y_ccw)
  ab = {
      "umbmark": (a_x, b_x),
      "umbmark_y": (a_y, b_y),
      "umbmark_xy": (0.5 * (a_x + a_y), 0.5 * (b_x + b_y)),
      "coupled": (ca_x, b_x),
      "coupled_y": (ca_y, b_y),
      "coupled_xy": (0.5 * (ca_x + ca_y), 0.5 * (b_x + b_y)),
  }
  out = {}
  for m, (a, b) in ab.items():
    out[m] = (a, b) + e_from_alpha_beta(a, b, side_m, b_n)
  return out


def avg_model_lengths(e_b, e_d, b_n, d_left_n, d_right_n):
  """Corrected b, D_L, D_R (section 3: avg model)."""
  d_l, d_r = true_diameters("avg", e_d, 1.0, d_left_n, d_right_n)
  return e_b * b_n, d_l, d_r


# --- Reading odocal's output ------------------------------------------------

_NUM = r"(-?[0-9.eE+-]+|-?inf|nan)"


def parse_dataset_yaml(path):
  """Parses the subset of dataset.yaml that `odocal simulate` writes."""
  text = open(path).read()

  def scalar(key):
    m = re.search(r"^\s*" + key + r":\s*" + _NUM + r"\s*$", text, re.M)
    return float(m.group(1)) if m else None

  ds = {
      "counts_per_rev": scalar("counts_per_rev"),
      "side_m": scalar("side_m"),
      "speed_mps": scalar("speed_mps"),
      "dt_s": scalar("dt_s"),
      "wheelbase_m": scalar("wheelbase_m"),
  }
  d = scalar("wheel_diameter_m")
  ds["d_left_m"] = d if d is not None else scalar("wheel_diameter_left_m")
  ds["d_right_m"] = d if d is not None else scalar("wheel_diameter_right_m")
  runs = []
  for block in re.split(r"^\s*- id:", text.split("\nruns:", 1)[1],
                        flags=re.M)[1:]:
    run = {"id": block.split("\n", 1)[0].strip().strip('"')}
    run["direction"] = re.search(r"direction:\s*(\w+)", block).group(1)
    enc = re.search(r"encoders:\s*\"?([^\"\n]+)\"?", block)
    run["encoders"] = enc.group(1).strip() if enc else None
    end = re.search(r"end:\s*\{([^}]*)\}", block).group(1)
    run["end"] = {k: float(v) for k, v in
                  re.findall(r"(\w+):\s*" + _NUM, end)}
    runs.append(run)
  ds["runs"] = runs
  truth = re.search(r"^truth:\s*\{([^}]*)\}", text, re.M)
  if truth:
    ds["truth"] = dict(re.findall(r"(\w+):\s*([^,\s]+)", truth.group(1)))
  return ds


def read_encoder_csv(path):
  with open(path) as f:
    rows = list(csv.reader(f))
  if rows[0] != ["t_s", "left_ticks", "right_ticks"]:
    raise ValueError("%s: unexpected header %r" % (path, rows[0]))
  times = [float(r[0]) for r in rows[1:]]
  ticks = [(int(r[1]), int(r[2])) for r in rows[1:]]
  return times, ticks


# --- The checks ---------------------------------------------------------------

class Checker:

  def __init__(self, odocal, datasets_dir, work_dir):
    self.odocal = odocal
    self.datasets_dir = datasets_dir
    self.work = work_dir
    self.passed = 0
    self.failed = 0

  def check(self, ok, name, detail=""):
    if ok:
      self.passed += 1
    else:
      self.failed += 1
    print("%s %s%s" % ("PASS" if ok else "FAIL", name,
                       (": " + detail) if detail else ""))
    sys.stdout.flush()
    return ok

  def run(self, args):
    p = subprocess.run([self.odocal] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout, p.stderr

  def calibrate_json(self, directory, methods, tag):
    out = os.path.join(self.work, tag + ".json")
    rc, _, err = self.run(["calibrate", directory, "--json=" + out,
                           "--methods=" + ",".join(methods)])
    if not self.check(rc == 0, tag + " calibrate exit status",
                      "" if rc == 0 else
                      "rc=%d %s" % (rc, err.strip()[-300:])):
      return None
    with open(out) as f:
      return json.load(f)

  # 1. Simulator ---------------------------------------------------------
  def check_simulation(self, tag, p):
    """Simulates with params p; returns (dataset, my eps) or None."""
    out = os.path.join(self.work, tag)
    flags = ["simulate", "--out=" + out, "--name=" + tag]
    # repr() of a float round-trips exactly; strings go as they are.
    flags += ["--%s=%s" % (k, v if isinstance(v, str) else repr(v))
              for k, v in sorted(p.items())]
    rc, _, err = self.run(flags)
    if not self.check(rc == 0, tag + " simulate exit status",
                      "" if rc == 0 else
                      "rc=%d %s" % (rc, err.strip()[-300:])):
      return None
    ds = parse_dataset_yaml(os.path.join(out, "dataset.yaml"))
    return self.check_dataset(tag, out, ds, p)

  def check_dataset(self, tag, out, ds, p):
    """Counts, times and (noise-free) ends of a simulated dataset."""
    cpr, side, b_n = ds["counts_per_rev"], ds["side_m"], ds["wheelbase_m"]
    dl_n, dr_n = ds["d_left_m"], ds["d_right_m"]
    noisy = p.get("endpoint_std_m", 0.0) > 0 or p.get("slip_std", 0.0) > 0
    # The controller runs on the nominal parameters (section 7).
    commanded = {
        d: commanded_ticks(d, side, b_n, dl_n, dr_n, cpr, ds["speed_mps"],
                           ds["dt_s"]) for d in ("cw", "ccw")}
    true_l, true_r = true_diameters(p.get("diameter_model", "avg"),
                                    p.get("e_d", 1.0), p.get("e_s", 1.0),
                                    dl_n, dr_n)
    true_b = p.get("e_b", 1.0) * b_n
    per_dir = {"cw": [], "ccw": []}
    n_runs = {"cw": 0, "ccw": 0}
    for run in ds["runs"]:
      d = run["direction"]
      n_runs[d] += 1
      times, ticks = commanded[d]
      name = "%s %s" % (tag, run["id"])
      if run["encoders"] is not None:
        got_t, got_ticks = read_encoder_csv(os.path.join(out,
                                                         run["encoders"]))
        bad = [k for k in range(min(len(ticks), len(got_ticks)))
               if ticks[k] != got_ticks[k]]
        self.check(len(got_ticks) == len(ticks) and not bad,
                   name + " counts (%d samples) equal commanded" % len(ticks),
                   "" if not bad and len(got_ticks) == len(ticks) else
                   "n=%d vs %d, first diff at sample %s: got %s expected %s" %
                   (len(got_ticks), len(ticks), bad[0] if bad else "-",
                    got_ticks[bad[0]] if bad else "-",
                    ticks[bad[0]] if bad else "-"))
        dt_err = max([abs(a - b) for a, b in zip(got_t, times)] + [0.0])
        self.check(len(got_t) == len(times) and dt_err <= kTimeTolerance_s,
                   name + " t_s = k*dt", "%d vs %d samples, max |dt| %.3g s"
                   % (len(got_t), len(times), dt_err))
      odo = integrate(ticks, dl_n, dr_n, b_n, cpr)
      end = run["end"]
      if not noisy:
        tx, ty, tth = integrate(ticks, true_l, true_r, true_b, cpr)
        err = max(abs(end["x_m"] - tx), abs(end["y_m"] - ty))
        self.check(err <= kEndPositionTolerance_m,
                   name + " measured end = true integration",
                   "got (%.17g, %.17g) expected (%.17g, %.17g), |err| %.3g m"
                   % (end["x_m"], end["y_m"], tx, ty, err))
        if "yaw_rad" in end:
          e = abs(wrap(end["yaw_rad"] - tth))
          self.check(e <= kEndYawTolerance_rad, name + " measured end yaw",
                     "|err| %.3g rad" % e)
      per_dir[d].append((end["x_m"] - odo[0], end["y_m"] - odo[1]))
    eps = {d: (sum(e[0] for e in v) / len(v), sum(e[1] for e in v) / len(v))
           for d, v in per_dir.items()}
    want = p.get("runs_per_direction", 5)
    self.check(n_runs["cw"] == want and n_runs["ccw"] == want,
               tag + " runs per direction", "%r" % n_runs)
    return ds, eps

  # 2. Closed forms ---------------------------------------------------------
  def check_closed_forms(self, tag, directory, ds, eps):
    methods = ["umbmark", "umbmark_y", "umbmark_xy", "coupled", "coupled_y",
               "coupled_xy"]
    res = self.calibrate_json(directory, methods, tag)
    if res is None:
      return
    re_got = res.get("return_errors", {})
    for d in ("cw", "ccw"):
      try:
        got = (re_got[d]["x_m"], re_got[d]["y_m"])
        err = max(abs(got[0] - eps[d][0]), abs(got[1] - eps[d][1]))
      except (KeyError, TypeError):
        got, err = None, float("inf")
      self.check(err <= kReturnErrorTolerance_m,
                 "%s return error %s" % (tag, d),
                 "got %r expected %r" % (got, eps[d]))
    mine = closed_forms(eps, ds["side_m"], ds["wheelbase_m"])
    for m in methods:
      a, b, e_b, e_d = mine[m]
      est = res.get("estimates", {}).get(m)
      if est is None:
        self.check(False, "%s %s present" % (tag, m))
        continue
      pairs = [("E_b", e_b), ("E_d", e_d)]
      if "alpha_rad" in est:
        pairs.append(("alpha_rad", a))
      if "beta_rad" in est:
        pairs.append(("beta_rad", b))
      bad = ["%s got %.17g expected %.17g" % (k, est.get(k, float("nan")), v)
             for k, v in pairs
             if not abs(est.get(k, float("nan")) - v) <= kClosedFormTolerance]
      self.check(not bad, "%s %s %s" % (tag, m, "/".join(k for k, _ in pairs)),
                 "; ".join(bad) if bad else
                 "E_b %.12f E_d %.12f" % (e_b, e_d))
      lengths = avg_model_lengths(e_b, e_d, ds["wheelbase_m"], ds["d_left_m"],
                                  ds["d_right_m"])
      keys = ("wheelbase_m", "wheel_diameter_left_m", "wheel_diameter_right_m")
      bad = ["%s got %r expected %.17g" % (k, est.get(k), v)
             for k, v in zip(keys, lengths)
             if not abs(est.get(k, float("nan")) - v)
             <= kCalibratedLengthTolerance_m]
      self.check(not bad, "%s %s b, D_L, D_R (avg model)" % (tag, m),
                 "; ".join(bad))

  # 3. OptiOdom -------------------------------------------------------------
  def check_optiodom(self):
    square = os.path.join(self.datasets_dir, "optiodom", "square")
    published = {}
    with open(os.path.join(self.datasets_dir, "optiodom",
                           "published-results.csv")) as f:
      for row in csv.DictReader(f):
        if row["method"] == "umbmark" and row["path"] == "square":
          published[row["recording"]] = row
    self.check(len(published) == 3, "optiodom published UMBmark rows",
               "%d rows" % len(published))
    for rec in sorted(published):
      directory = os.path.join(square, rec)
      meta = {}
      with open(os.path.join(directory, rec + "_metadata.csv")) as f:
        for row in csv.reader(f):
          if row:
            meta[row[0]] = [c for c in row[1:] if c != ""]
      cpr = float(meta["ngear"][0]) * float(meta["encRes"][0])
      b_n = float(meta["Li"][0])
      dr_n, dl_n = float(meta["Di"][0]), float(meta["Di"][1])
      n = int(meta["N"][0])
      side = float(meta["L"][0])
      per_dir = {"cw": [], "ccw": []}
      for i in range(1, n + 1):
        with open(os.path.join(directory, "%s_run-%02d.csv" % (rec, i))) as f:
          rows = [[float(c) for c in r] for r in csv.reader(f) if r]
        # Counts are increments per row (right first); cumulate from 0.
        cum_l = cum_r = 0
        ticks = [(0, 0)]
        for r in rows:
          cum_r += int(r[4])
          cum_l += int(r[5])
          ticks.append((cum_l, cum_r))
        odo = integrate(ticks, dl_n, dr_n, b_n, cpr)
        d = "cw" if i <= n // 2 else "ccw"
        per_dir[d].append((rows[-1][1] - odo[0], rows[-1][2] - odo[1]))
      eps = {d: (sum(e[0] for e in v) / len(v), sum(e[1] for e in v) / len(v))
             for d, v in per_dir.items()}
      _, _, e_b, e_d = closed_forms(eps, side, b_n)["umbmark"]
      mine = avg_model_lengths(e_b, e_d, b_n, dl_n, dr_n)
      pub = published[rec]
      want = (float(pub["b_m"]), float(pub["Dl_m"]), float(pub["Dr_m"]))
      err = max(abs(a - b) for a, b in zip(mine, want))
      self.check(err <= kPublishedTolerance_m,
                 "optiodom %s own UMBmark x b, D_L, D_R = published" % rec,
                 "own (%.7f, %.7f, %.7f) published (%s, %s, %s)" %
                 (mine + want))
      res = self.calibrate_json(directory, ["umbmark"], "optiodom-" + rec)
      if res is None:
        continue
      est = res.get("estimates", {}).get("umbmark", {})
      got = tuple(est.get(k, float("nan")) for k in
                  ("wheelbase_m", "wheel_diameter_left_m",
                   "wheel_diameter_right_m"))
      err = max(abs(a - b) for a, b in zip(got, want))
      self.check(err <= kPublishedTolerance_m,
                 "optiodom %s odocal umbmark b, D_L, D_R = published" % rec,
                 "odocal (%.7f, %.7f, %.7f)" % got)
      err = max(abs(est.get("E_b", float("nan")) - e_b),
                abs(est.get("E_d", float("nan")) - e_d))
      self.check(err <= kClosedFormTolerance,
                 "optiodom %s odocal umbmark E_b, E_d = own" % rec,
                 "odocal (%.12f, %.12f) own (%.12f, %.12f)" %
                 (est.get("E_b", float("nan")), est.get("E_d", float("nan")),
                  e_b, e_d))

  # 4. Refinement -----------------------------------------------------------
  def check_refined(self, tag, p):
    r = self.check_simulation(tag, p)
    if r is None:
      return
    res = self.calibrate_json(os.path.join(self.work, tag), ["refined"], tag)
    if res is None:
      return
    est = res.get("estimates", {}).get("refined", {})
    got = (est.get("E_b", float("nan")), est.get("E_d", float("nan")))
    err = max(abs(got[0] - p["e_b"]), abs(got[1] - p["e_d"]))
    self.check(err <= kRefinedTolerance, tag + " refined = truth",
               "got (%.15f, %.15f) truth (%r, %r), |err| %.3g" %
               (got + (p["e_b"], p["e_d"], err)))


# Parameter sets: fractional counts per revolution, non-default robots,
# sides 0.3 / 1.7 / 4 / 12 m, speeds and dt giving non-integer segment
# durations, E_b / E_d away from 1, all three diameter models.
SIMULATIONS = [
    ("sim-a-0.3m-avg", dict(side_m=0.3, counts_per_rev=2796.8,
                            wheel_diameter_m=0.084, wheelbase_m=0.2,
                            speed_mps=0.17, dt_s=0.07, e_b=0.98, e_d=1.02,
                            diameter_model="avg", runs_per_direction=2,
                            yaw_std_rad=0.0)),
    ("sim-b-1.7m-left", dict(side_m=1.7, counts_per_rev=10000.0,
                             wheel_diameter_m=0.15, wheelbase_m=0.385,
                             speed_mps=0.23, dt_s=0.03, e_b=1.03, e_d=0.97,
                             diameter_model="left", runs_per_direction=2)),
    ("sim-c-4m-right", dict(side_m=4.0, counts_per_rev=4096.5,
                            wheel_diameter_m=0.2, wheelbase_m=0.5,
                            speed_mps=0.35, dt_s=0.11, e_b=0.95, e_d=1.05,
                            diameter_model="right", runs_per_direction=2,
                            yaw_std_rad=0.0)),
    ("sim-d-12m-avg", dict(side_m=12.0, counts_per_rev=2796.8,
                           wheel_diameter_m=0.1, wheelbase_m=0.3,
                           speed_mps=0.9, dt_s=0.13, e_b=1.01, e_d=0.99,
                           diameter_model="avg", runs_per_direction=1)),
    # 2.1 / 0.35 / 0.1 = 60.00000000000001 in doubles: exercises the
    # "- 1e-9" of K (without it each straight would get a 61st sample).
    ("sim-e-2.1m-avg-es", dict(side_m=2.1, counts_per_rev=1234.5,
                             wheel_diameter_m=0.12, wheelbase_m=0.33,
                             speed_mps=0.35, dt_s=0.1, e_b=0.993, e_d=1.007,
                             e_s=1.02, diameter_model="avg",
                             runs_per_direction=1)),
]
# Endpoint noise (and slip, which touches only the true arcs, not the
# commanded counts): counts are still checked, the closed forms use the
# noisy measured ends.
NOISY = [
    ("noisy-f-2m", dict(side_m=2.0, e_b=0.99, e_d=0.99, endpoint_std_m=0.02,
                        seed=7, runs_per_direction=3, speed_mps=0.4,
                        dt_s=0.1)),
    ("noisy-g-0.75m-slip", dict(side_m=0.75, counts_per_rev=2796.8,
                                wheel_diameter_m=0.084, wheelbase_m=0.2,
                                e_b=1.015, e_d=1.004, slip_std=0.01,
                                endpoint_std_m=0.005, seed=3,
                                runs_per_direction=3, speed_mps=0.21,
                                dt_s=0.05)),
]


def main():
  ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
  ap.add_argument("--odocal", required=True, help="path of the odocal binary")
  ap.add_argument("--datasets", required=True,
                  help="the project's datasets/ directory")
  ap.add_argument("--keep", action="store_true",
                  help="keep the temporary directory (printed)")
  args = ap.parse_args()
  if not os.access(args.odocal, os.X_OK):
    print("check_conventions.py: --odocal %s: not an executable" % args.odocal,
          file=sys.stderr)
    return 2
  work = tempfile.mkdtemp(prefix="odocal-independent-")
  c = Checker(os.path.abspath(args.odocal), args.datasets, work)

  def guarded(name, fn, *fn_args):
    # Unreadable or malformed output from odocal is a failed check, not a
    # traceback without the summary line.
    try:
      return fn(*fn_args)
    except Exception as e:  # pylint: disable=broad-except
      c.check(False, name + " output readable", "%s: %s" %
              (type(e).__name__, e))
      return None

  def simulation_and_closed_forms(tag, p):
    r = c.check_simulation(tag, p)
    if r is not None:
      c.check_closed_forms(tag, os.path.join(work, tag), *r)

  def bundled_dataset():
    bundled = os.path.join(args.datasets, "sim-paper-4m")
    ds = parse_dataset_yaml(os.path.join(bundled, "dataset.yaml"))
    truth = ds.get("truth", {})
    p = {"e_b": float(truth.get("E_b", 1)), "e_d": float(truth.get("E_d", 1)),
         "diameter_model": truth.get("diameter_model", "avg"),
         "runs_per_direction": sum(r["direction"] == "cw" for r in ds["runs"])}
    r = c.check_dataset("bundled sim-paper-4m", bundled, ds, p)
    c.check_closed_forms("bundled-sim-paper-4m", bundled, *r)

  try:
    for tag, p in SIMULATIONS + NOISY:
      guarded(tag, simulation_and_closed_forms, tag, p)
    # The bundled simulated dataset reproduces from its own yaml + truth.
    guarded("bundled sim-paper-4m", bundled_dataset)
    guarded("optiodom", c.check_optiodom)
    guarded("refined-4m", c.check_refined, "refined-4m",
            dict(side_m=4.0, e_b=0.99, e_d=1.01, runs_per_direction=2))
  finally:
    if args.keep:
      print("kept " + work)
    else:
      shutil.rmtree(work, ignore_errors=True)
  print("%d passed, %d failed" % (c.passed, c.failed))
  return 1 if c.failed else 0


if __name__ == "__main__":
  sys.exit(main())
