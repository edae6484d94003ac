#!/usr/bin/env python3
"""Measures what the second-order bias formulas of CONVENTIONS section 8 leave.

The tolerances of tests/closed_form_test.cc (RoundTripsFollowTheSecondOrder-
BiasOfEachForm) and tests/calibration_test.cc (BorensteinMeasure...) are
c * order^n with order = |alpha| + |beta|. This script measures the
coefficient c of each remainder on a grid of squares and errors, with the
independent pure-Python simulator and closed forms of check_conventions.py
(written from CONVENTIONS.md, not from odocal's C++), driven exactly like
the tests: the paper's robot (D = 0.15 m, b = 0.385 m, 10000 counts/rev),
0.2 m/s, dt = 0.1 s, avg model, no noise, one run per direction.

Grid: L in {0.2, 0.5, 1, 2, 3, 4} m, E_b and E_d each in {0.99, 0.995,
1.005, 1.01} (the tests' cases lie on it). Prints, per quantity, the largest
ratio |remainder| / order^n over the grid and where it occurs.

Usage: python3 tests/independent/closed_form_remainder.py
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_conventions import (closed_forms, commanded_ticks,  # noqa: E402
                               integrate, true_diameters)

D_N, B_N, CPR, SPEED, DT = 0.15, 0.385, 10000.0, 0.2, 0.1
SIDES = [0.2, 0.5, 1.0, 2.0, 3.0, 4.0]
ERRORS = [0.99, 0.995, 1.005, 1.01]


def return_errors(side, e_b, e_d):
  true_l, true_r = true_diameters("avg", e_d, 1.0, D_N, D_N)
  eps = {}
  for d in ("cw", "ccw"):
    _, ticks = commanded_ticks(d, side, B_N, D_N, D_N, CPR, SPEED, DT)
    odo = integrate(ticks, D_N, D_N, B_N, CPR)
    act = integrate(ticks, true_l, true_r, e_b * B_N, CPR)
    eps[d] = (act[0] - odo[0], act[1] - odo[1])
  return eps


def after_emax(side, e_b, e_d, e_b_hat, e_d_hat):
  """E_max,syst of the nominal-commanded runs re-integrated with E_b^, E_d^."""
  true_l, true_r = true_diameters("avg", e_d, 1.0, D_N, D_N)
  hat_l, hat_r = true_diameters("avg", e_d_hat, 1.0, D_N, D_N)
  radii = []
  for d in ("cw", "ccw"):
    _, ticks = commanded_ticks(d, side, B_N, D_N, D_N, CPR, SPEED, DT)
    odo = integrate(ticks, hat_l, hat_r, e_b_hat * B_N, CPR)
    act = integrate(ticks, true_l, true_r, e_b * B_N, CPR)
    radii.append(math.hypot(act[0] - odo[0], act[1] - odo[1]))
  return max(radii)


def first_order_emax(side, a, b):
  return 2.0 * math.sqrt(2.0) * side * max(abs(a + b), abs(a - b))


def main():
  worst = {}

  def record(name, ratio, where):
    if name not in worst or ratio > worst[name][0]:
      worst[name] = (ratio, where)

  for side in SIDES:
    for e_b in ERRORS:
      for e_d in ERRORS:
        a = 0.5 * math.pi * (1.0 - 1.0 / e_b)
        be = 2.0 * side * (e_d - 1.0) / ((e_d + 1.0) * e_b * B_N)
        order = abs(a) + abs(be)
        eps = return_errors(side, e_b, e_d)
        cf = closed_forms(eps, side, B_N)
        where = "L=%g E_b=%g E_d=%g" % (side, e_b, e_d)
        expected = {
            "umbmark": a - a * a - 1.5 * be * be,
            "umbmark_y": a + 2 * a * a + 2.5 * be * be,
            "umbmark_xy": a + 0.5 * a * a + 0.5 * be * be,
        }
        # Neglected: the third-order terms and, in the x form only, a term
        # -(E_d - 1)^2 / 2 that does not depend on L (in-place turns with
        # unequal wheels also translate the robot; section 8's expansion in
        # alpha and beta omits it, and (E_d - 1) ~ beta b_n / L makes it
        # matter on small squares). Their size: order^3 + (E_d - 1)^2.
        neglected = order ** 3 + (e_d - 1.0) ** 2
        for m, want in expected.items():
          record("alpha " + m + " / order^3",
                 abs(cf[m][0] - want) / order ** 3, where)
          record("alpha " + m + " / (order^3 + (E_d-1)^2)",
                 abs(cf[m][0] - want) / neglected, where)
          record("beta " + m + " / order^2",
                 abs(cf[m][1] - be) / order ** 2, where)
        # Coupled x: the second-order x form plus the first-order shift
        # -(pi b_n/4L) beta with the TRUE beta; what is left beyond the x
        # form's third-order remainder is (pi b_n/4L) (beta_x - beta).
        k = math.pi * B_N / (4.0 * side)
        coupled_left = abs(cf["coupled"][0] - (expected["umbmark"] - k * be))
        record("alpha coupled / (order^3 + (E_d-1)^2 + (pi b/4L) order^2)",
               coupled_left / (neglected + k * order ** 2), where)
        # Borenstein's E_max,syst against the first-order formula.
        emax = max(math.hypot(*eps["cw"]), math.hypot(*eps["ccw"]))
        record("E_max - first order / (L order^2)",
               abs(emax - first_order_emax(side, a, be)) /
               (side * order ** 2), where)
        # After correction with each form's estimate (avg model): the true
        # robot's ends against odometry with the corrected parameters.
        for m in cf:
          _, _, e_b_hat, e_d_hat = cf[m]
          after = after_emax(side, e_b, e_d, e_b_hat, e_d_hat)
          a_after = 0.5 * math.pi * (1.0 / e_b_hat - 1.0 / e_b)
          b_believed = 2.0 * side * (e_d_hat - 1.0) / (
              (e_d_hat + 1.0) * e_b_hat * B_N)
          b_after = be - b_believed
          order_after = abs(a_after) + abs(b_after)
          record("E_max after - first order / (L order order_after)",
                 abs(after - first_order_emax(side, a_after, b_after)) /
                 (side * order * order_after), where + " " + m)
  for name in sorted(worst):
    print("%-58s %.4g  at %s" % (name, worst[name][0], worst[name][1]))
  return 0


if __name__ == "__main__":
  sys.exit(main())
