#!/usr/bin/python3
"""The numpy twin (benchmarks/python/relative_motions.py) against
`odocal calibrate --methods=refined --json` on the same simulated sessions.

Two sessions of `odocal simulate --type=relative_motions`: a lidar (2000
intervals, mount (0.12, -0.05, -1.6), 2 mm / 2 mrad noise, 5 % gross
outliers) and a gyro (2000 intervals, bias 4 mrad/s, 3 % outliers: one
noise group trims at most 1 % per round, 5 % in five rounds, which leaves
some of 5 % planted ones in and inflates the noise). Both estimators fit
the same least squares after the same trimming rule, so they must agree far
inside the reported std: each estimate within 0.1 of odocal's std of it,
each std within 10 % of odocal's. (One interval trimmed by one and not the
other moves an estimate by about its influence, sqrt(1 / n) times its
normalised error, under 0.1 std at n = 2000 and the 99.9 % quantile.)
Both must also hold the truth within 4 reported stds. Then the twin's
analytic Jacobian against central differences (--self_test).

Usage: relative_motions_twin_test.py ODOCAL_BINARY REPO_ROOT
"""
import json
import os
import subprocess
import sys
import tempfile

TRUTH = {"E_b": 1.02, "E_d": 0.99, "E_s": 1.01}
MOUNT = {"x_m": 0.12, "y_m": -0.05, "yaw_rad": -1.6}
GYRO_BIAS = 0.004
AGREE_STDS = 0.1
STD_RATIO = 0.10
TRUTH_STDS = 4.0


def run(args):
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit("%s: exit %d\n%s" % (" ".join(args), result.returncode,
                                               result.stderr))
    return result.stdout


def check(name, twin, cpp, cpp_std, twin_std, truth, failures):
    line = "%-16s twin %.9g  odocal %.9g +- %.3g  truth %s" % (
        name, twin, cpp, cpp_std, truth)
    print(line)
    if not abs(twin - cpp) <= AGREE_STDS * cpp_std:
        failures.append("%s: twin %.9g vs odocal %.9g (std %.3g)" %
                        (name, twin, cpp, cpp_std))
    if not abs(twin_std / cpp_std - 1.0) <= STD_RATIO:
        failures.append("%s: std twin %.3g vs odocal %.3g" %
                        (name, twin_std, cpp_std))
    if truth is not None and not abs(cpp - truth) <= TRUTH_STDS * cpp_std:
        failures.append("%s: odocal %.9g is %.1f stds from the truth %.9g" %
                        (name, cpp, abs(cpp - truth) / cpp_std, truth))


def compare(odocal, twin_script, directory, yaw_only, failures):
    cpp_json = os.path.join(directory, "cpp.json")
    run([odocal, "calibrate", directory, "--methods=refined",
         "--json=" + cpp_json])
    with open(cpp_json) as f:
        cpp = json.load(f)["estimates"]["refined"]
    if not cpp.get("usable", False):
        failures.append("%s: odocal's refined estimate is not usable: %s" %
                        (directory, cpp.get("reason")))
        return
    twin = json.loads(run(["/usr/bin/python3", twin_script, directory]))
    # The same trimming rule on the same residuals: the same outliers, give
    # or take the borderline ones (1 % of the intervals), and the same
    # inlier noise (to 2 %, what one interval more or less changes).
    if abs(twin["num_outliers"] - cpp["num_outliers"]) > 0.01 * twin["intervals"]:
        failures.append("outliers: twin %d, odocal %d" %
                        (twin["num_outliers"], cpp["num_outliers"]))
    noises = [("yaw_std_rad", "motion_yaw_std_rad")]
    if not yaw_only:
        noises.append(("position_std_m", "motion_position_std_m"))
    for twin_key, cpp_key in noises:
        print("%-16s twin %.6g  odocal %.6g" % (cpp_key, twin[twin_key], cpp[cpp_key]))
        if not abs(twin[twin_key] / cpp[cpp_key] - 1.0) <= 0.02:
            failures.append("%s: twin %.6g, odocal %.6g" %
                            (cpp_key, twin[twin_key], cpp[cpp_key]))
    for key in ("E_b", "E_d"):
        check(key, twin[key], cpp[key], cpp[key + "_std"], twin[key + "_std"],
              TRUTH[key], failures)  # The gyro session has E_s = 1.
    if yaw_only:
        check("gyro_bias_rad_s", twin["gyro_bias_rad_s"], cpp["gyro_bias_rad_s"],
              cpp["gyro_bias_rad_s_std"], twin["gyro_bias_rad_s_std"],
              GYRO_BIAS, failures)
        return
    check("E_s", twin["E_s"], cpp["E_s"], cpp["E_s_std"], twin["E_s_std"],
          TRUTH["E_s"], failures)
    for key in ("x_m", "y_m", "yaw_rad"):
        check("mount." + key, twin["sensor_mount"][key],
              cpp["sensor_mount"][key], cpp["sensor_mount"][key + "_std"],
              twin["sensor_mount"][key + "_std"], MOUNT[key], failures)


def main():
    odocal, root = sys.argv[1], sys.argv[2]
    twin_script = os.path.join(root, "benchmarks/python/relative_motions.py")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        lidar = os.path.join(tmp, "lidar")
        run([odocal, "simulate", "--type=relative_motions", "--out=" + lidar,
             "--intervals=2000", "--e_b=1.02", "--e_d=0.99", "--e_s=1.01",
             "--mount_x_m=0.12", "--mount_y_m=-0.05", "--mount_yaw_rad=-1.6",
             "--motion_position_std_m=0.002", "--motion_yaw_std_rad=0.002",
             "--outlier_fraction=0.05", "--seed=21"])
        compare(odocal, twin_script, lidar, False, failures)
        gyro = os.path.join(tmp, "gyro")
        run([odocal, "simulate", "--type=relative_motions", "--out=" + gyro,
             "--intervals=2000", "--e_b=1.02", "--e_d=0.99", "--yaw_only",
             "--gyro_bias_rad_s=0.004", "--motion_yaw_std_rad=0.002",
             "--outlier_fraction=0.03", "--seed=22"])
        compare(odocal, twin_script, gyro, True, failures)
    print(run(["/usr/bin/python3", twin_script, "--self_test"]).strip())
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)


if __name__ == "__main__":
    main()
