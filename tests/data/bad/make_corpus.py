#!/usr/bin/env python3
"""Writes the corpus of broken datasets: one directory per bad-input class.

Each directory holds one broken dataset (an odocal dataset.yaml + CSVs, or an
OptiOdom recording) and a file 'expected_error' listing, one per line, the
substrings that the loader's one-line error must contain (the file, the line or
YAML key, and what is wrong). Run from anywhere: python3 make_corpus.py.
tests/dataset_loader_test.cc and tests/apps/info_cli_test.cc run every
directory. The files are committed; this script documents how they were made.
"""
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))

FORMAT = "format: odocal/1\n"
ROBOT = ("robot:\n  counts_per_rev: 10000\n  wheel_diameter_m: 0.15\n"
         "  wheelbase_m: 0.385\n")
EXPERIMENT = "experiment:\n  type: umbmark\n  side_m: 1.0\n"
RUN_CW = ("  - id: cw-01\n    direction: cw\n    encoders: cw-01.csv\n"
          "    end: {x_m: 0.01, y_m: -0.02, yaw_rad: 0.001}\n")
RUN_CCW = ("  - id: ccw-01\n    direction: ccw\n"
           "    end: {x_m: 0.01, y_m: 0.02}\n")
RUNS = "runs:\n" + RUN_CW + RUN_CCW
CSV_HEADER = "t_s,left_ticks,right_ticks\n"
CSV = CSV_HEADER + "0,0,0\n0.1,10,10\n0.2,20,20\n0.3,30,30\n0.4,40,40\n"


def manifest(fmt=FORMAT, robot=ROBOT, experiment=EXPERIMENT, runs=RUNS,
             extra=""):
    return fmt + robot + experiment + runs + extra


CASES = {}


def case(name, files, *expected):
    CASES[name] = (files, expected)


def odocal(name, yaml, *expected, csv=CSV, more=None):
    files = {"dataset.yaml": yaml, "cw-01.csv": csv}
    files.update(more or {})
    case(name, files, *expected)


# --- The manifest ---
case("missing-manifest", {}, "dataset.yaml: missing")
odocal("yaml-syntax-error",
       manifest(runs="runs:\n  - id: cw-01\n    end: {x_m: 0.01, y_m: [\n"),
       "dataset.yaml:", "YAML syntax error")
odocal("empty-manifest", "", "dataset.yaml: (top level): expected a map")
odocal("manifest-not-a-map", "- format: odocal/1\n",
       "dataset.yaml: (top level): expected a map")
odocal("binary-manifest", "format: odocal/1\n\x00\x01\x02robot:\n",
       "dataset.yaml: binary data")
odocal("deep-nesting", "format: odocal/1\nname: " + "[" * 5000 + "]" * 5000 + "\n",
       "dataset.yaml:", "YAML syntax error")
odocal("unknown-format", manifest(fmt="format: odocal/2\n"),
       'dataset.yaml: format: unknown format "odocal/2"')
odocal("missing-format", manifest(fmt=""), "dataset.yaml: format: missing")
odocal("duplicate-key",
       manifest(robot=ROBOT + "  wheelbase_m: 0.4\n"),
       "dataset.yaml: robot.wheelbase_m: duplicate key")
# --- robot ---
odocal("robot-missing-block", manifest(robot=""), "dataset.yaml: robot: missing")
odocal("robot-missing-wheelbase",
       manifest(robot=ROBOT.replace("  wheelbase_m: 0.385\n", "")),
       "dataset.yaml: robot.wheelbase_m: missing")
odocal("robot-missing-counts-per-rev",
       manifest(robot=ROBOT.replace("  counts_per_rev: 10000\n", "")),
       "dataset.yaml: robot.counts_per_rev: missing")
odocal("robot-negative-diameter",
       manifest(robot=ROBOT.replace("0.15", "-0.15")),
       'dataset.yaml: robot.wheel_diameter_m: must be positive, got "-0.15"')
odocal("robot-negative-wheelbase",
       manifest(robot=ROBOT.replace("0.385", "-0.385")),
       'dataset.yaml: robot.wheelbase_m: must be positive, got "-0.385"')
odocal("robot-non-numeric-wheelbase",
       manifest(robot=ROBOT.replace("0.385", "abc")),
       'dataset.yaml: robot.wheelbase_m: expected a number, got "abc"')
odocal("robot-non-numeric-diameter",
       manifest(robot=ROBOT.replace("0.15", "0.15m")),
       'dataset.yaml: robot.wheel_diameter_m: expected a number, got "0.15m"')
odocal("robot-zero-counts-per-rev",
       manifest(robot=ROBOT.replace("10000", "0")),
       'dataset.yaml: robot.counts_per_rev: must be positive, got "0"')
odocal("robot-nan-wheelbase", manifest(robot=ROBOT.replace("0.385", ".nan")),
       "dataset.yaml: robot.wheelbase_m: expected a finite number")
odocal("robot-infinite-counts-per-rev",
       manifest(robot=ROBOT.replace("10000", ".inf")),
       "dataset.yaml: robot.counts_per_rev: expected a finite number")
odocal("robot-diameter-is-a-list",
       manifest(robot=ROBOT.replace("0.15", "[0.15, 0.16]")),
       "dataset.yaml: robot.wheel_diameter_m: expected a number, got a list")
odocal("robot-only-left-diameter",
       manifest(robot=ROBOT.replace("wheel_diameter_m", "wheel_diameter_left_m")),
       "dataset.yaml: robot.wheel_diameter_right_m: missing")
odocal("robot-both-diameter-forms",
       manifest(robot=ROBOT + "  wheel_diameter_left_m: 0.15\n"),
       "dataset.yaml: robot.wheel_diameter_m: give either")
odocal("robot-unknown-key",
       manifest(robot=ROBOT.replace("wheelbase_m", "wheel_base_m")),
       "dataset.yaml: robot.wheel_base_m: unknown key")
odocal("robot-bad-counter-bits", manifest(robot=ROBOT + "  counter_bits: 1\n"),
       "dataset.yaml: robot.counter_bits: must be between 2 and 64")
odocal("robot-fractional-counter-bits",
       manifest(robot=ROBOT + "  counter_bits: 16.5\n"),
       "dataset.yaml: robot.counter_bits: expected an integer")
# --- experiment, measurement, truth ---
odocal("experiment-unknown-type",
       manifest(experiment=EXPERIMENT.replace("umbmark", "squares")),
       'dataset.yaml: experiment.type: expected umbmark, trajectories or '
       'relative_motions, got "squares"')
odocal("experiment-missing-side",
       manifest(experiment="experiment:\n  type: umbmark\n"),
       "dataset.yaml: experiment.side_m: missing")
odocal("experiment-zero-dt",
       manifest(experiment=EXPERIMENT + "  dt_s: 0\n"),
       'dataset.yaml: experiment.dt_s: must be positive, got "0"')
odocal("experiment-commanded-too-long",
       manifest(experiment=EXPERIMENT.replace("1.0", "1e9")),
       "dataset.yaml: runs[1].encoders: missing, and the commanded square")
odocal("measurement-negative-std",
       manifest(extra="measurement: {position_std_m: -0.01}\n"),
       "dataset.yaml: measurement.position_std_m: must be positive")
odocal("truth-bad-model",
       manifest(extra="truth: {E_b: 1, E_d: 1, diameter_model: middle}\n"),
       "dataset.yaml: truth.diameter_model: expected avg, left or right")
odocal("truth-missing-e-d", manifest(extra="truth: {E_b: 1}\n"),
       "dataset.yaml: truth.E_d: missing")
# --- runs ---
odocal("empty-runs", manifest(runs="runs: []\n"), "dataset.yaml: runs: empty")
odocal("missing-runs", manifest(runs=""), "dataset.yaml: runs: missing")
odocal("runs-not-a-list", manifest(runs="runs: {id: a}\n"),
       "dataset.yaml: runs: expected a list")
odocal("run-not-a-map", manifest(runs="runs:\n  - cw-01\n"),
       "dataset.yaml: runs[0]: expected a map")
odocal("unknown-direction",
       manifest(runs="runs:\n" + RUN_CW + RUN_CCW.replace("ccw\n", "up\n")),
       'dataset.yaml: runs[1].direction: expected cw or ccw, got "up"')
odocal("missing-direction",
       manifest(runs="runs:\n" + RUN_CW.replace("    direction: cw\n", "")),
       "dataset.yaml: runs[0].direction: missing")
odocal("duplicate-ids",
       manifest(runs="runs:\n" + RUN_CW + RUN_CCW.replace("ccw-01", "cw-01")),
       'dataset.yaml: runs[1].id: duplicate id "cw-01" (also runs[0])')
odocal("missing-id",
       manifest(runs="runs:\n" + RUN_CW.replace("  - id: cw-01\n    direction",
                                                "  - direction")),
       "dataset.yaml: runs[0].id: missing")
odocal("run-unknown-key",
       manifest(runs="runs:\n" + RUN_CW.replace("encoders:", "encoder:")),
       "dataset.yaml: runs[0].encoder: unknown key")
odocal("missing-end",
       manifest(runs="runs:\n" + RUN_CW + RUN_CCW.replace(
           "    end: {x_m: 0.01, y_m: 0.02}\n", "")),
       "dataset.yaml: runs[1].end: missing")
odocal("nan-end",
       manifest(runs="runs:\n" + RUN_CW.replace("x_m: 0.01", "x_m: .nan") +
                RUN_CCW),
       "dataset.yaml: runs[0].end.x_m: expected a finite number")
odocal("nan-end-yaw",
       manifest(runs="runs:\n" + RUN_CW.replace("yaw_rad: 0.001", "yaw_rad: nan") +
                RUN_CCW),
       "dataset.yaml: runs[0].end.yaw_rad: expected a finite number")
odocal("end-missing-y",
       manifest(runs="runs:\n" + RUN_CW + RUN_CCW.replace(", y_m: 0.02", "")),
       "dataset.yaml: runs[1].end.y_m: missing")
odocal("end-not-a-map",
       manifest(runs="runs:\n" + RUN_CW + RUN_CCW.replace(
           "{x_m: 0.01, y_m: 0.02}", "[0.01, 0.02]")),
       "dataset.yaml: runs[1].end: expected a map")
# --- encoder CSVs ---
case("missing-encoder-file", {"dataset.yaml": manifest()},
     "cw-01.csv: cannot open file", "runs[0].encoders")
odocal("empty-csv", manifest(), "cw-01.csv:1: file is empty", csv="")
odocal("blank-csv", manifest(), "cw-01.csv:1: file is blank", csv="\n\n")
odocal("binary-csv", manifest(), "cw-01.csv:1: byte 3: binary data (0x00)",
       csv="t_\x00s\x89\xff\x01\x02,left")
odocal("wrong-header", manifest(),
       'cw-01.csv:1: header: expected "t_s,left_ticks,right_ticks", got "t,left,right"',
       csv=CSV.replace(CSV_HEADER, "t,left,right\n"))
odocal("missing-column", manifest(),
       'cw-01.csv:1: header: expected "t_s,left_ticks,right_ticks", '
       'got "t_s,right_ticks,left"', "(columns in any order",
       csv=CSV.replace(CSV_HEADER, "t_s,right_ticks,left\n"))
odocal("repeated-column", manifest(),
       'cw-01.csv:1: header: column 4 "left_ticks" repeats column 2',
       csv=CSV_HEADER.replace("\n", ",left_ticks\n") +
       "0,0,0,0\n0.1,10,10,10\n")
odocal("ticks-and-radians", manifest(),
       "cw-01.csv:1: header: both left_ticks,right_ticks and left_rad,right_rad",
       csv="t_s,left_ticks,right_ticks,left_rad,right_rad\n"
       "0,0,0,0,0\n0.1,10,10,0.1,0.1\n")
odocal("tab-separated-csv", manifest(),
       "cw-01.csv:1: fields are separated by tabs; odocal reads "
       "comma-separated values",
       csv=CSV.replace(",", "\t"))
odocal("semicolon-separated-csv", manifest(),
       "cw-01.csv:1: fields are separated by semicolons; odocal reads "
       "comma-separated values",
       csv=CSV.replace(",", ";"))
odocal("cr-line-ends", manifest(),
       "cw-01.csv:1: byte 27: a line ends in CR alone",
       csv=CSV.replace("\n", "\r"))
odocal("comment-before-header", manifest(),
       "cw-01.csv:1: comment line before the header",
       csv="# logged 2026-12-01\n" + CSV)
odocal("blank-line-before-header", manifest(),
       "cw-01.csv:1: blank line before the header", csv="\n" + CSV)
odocal("time-out-of-range", manifest(),
       'cw-01.csv:3: t_s: number out of range of a double, got "1e400"',
       csv=CSV.replace("0.1,10,10", "1e400,10,10"))
odocal("header-only-csv", manifest(), "cw-01.csv:2: t_s: 0 samples",
       csv=CSV_HEADER)
odocal("single-sample-csv", manifest(), "cw-01.csv:3: t_s: 1 samples",
       csv=CSV_HEADER + "0,0,0\n")
odocal("non-integer-count", manifest(),
       'cw-01.csv:4: left_ticks: expected an integer, got "12a"',
       csv=CSV.replace("0.2,20,20", "0.2,12a,20"))
odocal("fractional-count", manifest(),
       'cw-01.csv:5: right_ticks: expected an integer, got "30.5"',
       csv=CSV.replace("0.3,30,30", "0.3,30,30.5"))
odocal("empty-count", manifest(),
       'cw-01.csv:3: right_ticks: expected an integer, got ""',
       csv=CSV.replace("0.1,10,10", "0.1,10,"))
odocal("short-row", manifest(),
       "cw-01.csv:5: right_ticks: missing (row has 2 fields, expected 3)",
       csv=CSV.replace("0.3,30,30", "0.3,30"))
odocal("long-row", manifest(),
       "cw-01.csv:3: column 4: extra field",
       csv=CSV.replace("0.1,10,10", "0.1,10,10,10"))
odocal("blank-line-in-csv", manifest(), "cw-01.csv:4: blank line between rows",
       csv=CSV.replace("0.1,10,10\n", "0.1,10,10\n\n"))
odocal("nan-time", manifest(),
       'cw-01.csv:3: t_s: expected a finite number, got "nan"',
       csv=CSV.replace("0.1,10,10", "nan,10,10"))
odocal("non-numeric-time", manifest(),
       'cw-01.csv:3: t_s: expected a number, got "0.1s"',
       csv=CSV.replace("0.1,10,10", "0.1s,10,10"))
odocal("backwards-time", manifest(),
       "cw-01.csv:5: t_s: time does not increase (0.1 after 0.2)",
       csv=CSV.replace("0.3,30,30", "0.1,30,30"))
odocal("repeated-time", manifest(), "cw-01.csv:4: t_s: time does not increase",
       csv=CSV.replace("0.2,20,20", "0.1,20,20"))
odocal("count-overflow", manifest(),
       "cw-01.csv:3: left_ticks/right_ticks: count jumps beyond the int64 range",
       csv=CSV_HEADER + "0,9223372036854775807,0\n0.1,-9223372036854775808,0\n")
odocal("count-too-large", manifest(),
       'cw-01.csv:2: left_ticks: expected an integer, got "9223372036854775808"',
       csv=CSV_HEADER + "0,9223372036854775808,0\n0.1,1,1\n")
# --- the dataset directory is a boundary; names and paths are printable ---
odocal("encoders-dot-dot", manifest(
    runs=RUNS.replace("encoders: cw-01.csv",
                      "encoders: ../backwards-time/cw-01.csv")),
       'dataset.yaml: runs[0].encoders: "../backwards-time/cw-01.csv" leads '
       'outside the dataset directory ("..")', "(line 12)")
odocal("encoders-absolute", manifest(
    runs=RUNS.replace("encoders: cw-01.csv", "encoders: /etc/hostname")),
       'dataset.yaml: runs[0].encoders: "/etc/hostname" leads outside the '
       'dataset directory (an absolute path)')
case("encoders-symlink-outside",
     {"dataset.yaml": manifest(), "cw-01.csv": ("symlink",
                                                "../backwards-time/cw-01.csv")},
     'dataset.yaml: runs[0].encoders: "cw-01.csv" leads outside the dataset '
     'directory (a symbolic link)')
odocal("name-with-newline", manifest(extra='name: "pioneer\\nrobot: x"\n'),
       'dataset.yaml: name: control character 0x0a at character 8 of '
       '"pioneer\\x0arobot: x"')
odocal("id-with-nul", manifest(runs=RUNS.replace("id: cw-01", 'id: "cw\\0-01"')),
       "dataset.yaml: runs[0].id: control character 0x00 at character 3")
odocal("encoders-with-escape", manifest(
    runs=RUNS.replace("encoders: cw-01.csv", 'encoders: "cw-01\\e[2J.csv"')),
       "dataset.yaml: runs[0].encoders: control character 0x1b at character 6")
odocal("robot-wheelbase-out-of-range",
       manifest(robot=ROBOT.replace("0.385", "1e400")),
       'dataset.yaml: robot.wheelbase_m: number out of range of a double, '
       'got "1e400"')
# --- trajectories and ground truth ---
TRAJ_EXP = "experiment:\n  type: trajectories\n"
GT = "t_s,x_m,y_m,yaw_rad\n0,0,0,0\n0.1,0.1,0,0\n0.2,0.2,0.01,0.1\n"
TRAJ_RUN = ("runs:\n  - id: loop-01\n    encoders: cw-01.csv\n"
            "    ground_truth: loop-01-gt.csv\n")
odocal("trajectories-missing-ground-truth",
       manifest(experiment=TRAJ_EXP,
                runs=TRAJ_RUN.replace("    ground_truth: loop-01-gt.csv\n", "")),
       "dataset.yaml: runs[0].ground_truth: missing")
odocal("trajectories-missing-encoders",
       manifest(experiment=TRAJ_EXP,
                runs=TRAJ_RUN.replace("    encoders: cw-01.csv\n", "")),
       "dataset.yaml: runs[0].encoders: missing", more={"loop-01-gt.csv": GT})
odocal("trajectories-with-side",
       manifest(experiment=TRAJ_EXP + "  side_m: 1\n", runs=TRAJ_RUN),
       "dataset.yaml: experiment.side_m: only valid for type umbmark",
       more={"loop-01-gt.csv": GT})
odocal("ground-truth-wrong-header", manifest(experiment=TRAJ_EXP, runs=TRAJ_RUN),
       'loop-01-gt.csv:1: header: expected "t_s,x_m,y_m,yaw_rad"',
       "runs[0].ground_truth",
       more={"loop-01-gt.csv": GT.replace("t_s,x_m,y_m,yaw_rad", "t,x,y,yaw")})
odocal("ground-truth-nan", manifest(experiment=TRAJ_EXP, runs=TRAJ_RUN),
       'loop-01-gt.csv:3: y_m: expected a finite number, got "NaN"',
       more={"loop-01-gt.csv": GT.replace("0.1,0.1,0,0", "0.1,0.1,NaN,0")})
odocal("ground-truth-missing-file", manifest(experiment=TRAJ_EXP, runs=TRAJ_RUN),
       "loop-01-gt.csv: cannot open file")

# --- Relative motions (drive-01.csv: one interval per row) ---
MOT_ROBOT = "robot:\n  wheel_diameter_m: 0.15\n  wheelbase_m: 0.385\n"
MOT_EXP = "experiment:\n  type: relative_motions\n"
MOT_RUNS = "runs:\n  - id: drive-01\n    motions: drive-01.csv\n"
MOT_HEADER = "t_s,dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n"
MOT_ROWS = ("0,0.8,2.0,2.2,0.15,0.004,0.05\n0.8,0.8,2.1,1.9,0.15,-0.003,-0.03\n"
            "1.6,0.8,2.0,2.0,0.15,0.0,0.0\n")
MOT = MOT_HEADER + MOT_ROWS


def mot_manifest(robot=MOT_ROBOT, experiment=MOT_EXP, runs=MOT_RUNS, extra=""):
    return FORMAT + robot + experiment + runs + extra


def motions(name, *expected, csv=MOT, yaml=None, more=None):
    files = {"dataset.yaml": yaml if yaml is not None else mot_manifest(),
             "drive-01.csv": csv}
    files.update(more or {})
    case(name, files, *expected)


IN_MANIFEST = "(runs[0].motions in "
motions("motions-empty-file", "drive-01.csv:1: file is empty", IN_MANIFEST,
        csv="")
motions("motions-header-only", "drive-01.csv:2: dt_s: no intervals",
        csv=MOT_HEADER)
motions("motions-nan", 'drive-01.csv:3: dx_m: expected a finite number, got "nan"',
        csv=MOT.replace("0.8,0.8,2.1,1.9,0.15", "0.8,0.8,2.1,1.9,nan"))
motions("motions-infinite-yaw",
        'drive-01.csv:4: dyaw_rad: expected a finite number, got "inf"',
        csv=MOT.replace("0.15,0.0,0.0", "0.15,0.0,inf"))
motions("motions-non-numeric-rotation",
        'drive-01.csv:2: left_rad: expected a number, got "2.0rad"',
        csv=MOT.replace("0,0.8,2.0,", "0,0.8,2.0rad,"))
motions("motions-number-out-of-range", "drive-01.csv:2: right_rad:",
        "out of range", csv=MOT.replace("2.0,2.2,", "2.0,1e400,"))
motions("motions-empty-field", 'drive-01.csv:3: dy_m: expected a number, got ""',
        csv=MOT.replace("0.15,-0.003,", "0.15,,"))
motions("motions-zero-dt", 'drive-01.csv:3: dt_s: must be > 0, got "0"',
        csv=MOT.replace("0.8,0.8,2.1", "0.8,0,2.1"))
motions("motions-negative-dt", 'drive-01.csv:2: dt_s: must be > 0, got "-0.8"',
        csv=MOT.replace("0,0.8,2.0,2.2", "0,-0.8,2.0,2.2"))
motions("motions-backwards-time",
        "drive-01.csv:4: t_s: time does not increase (0.5 after 0.8)",
        csv=MOT.replace("1.6,0.8", "0.5,0.8"))
motions("motions-repeated-time",
        "drive-01.csv:3: t_s: time does not increase (0 after 0)",
        csv=MOT.replace("0.8,0.8,2.1", "0,0.8,2.1"))
motions("motions-missing-dt-column", "drive-01.csv:1: dt_s: missing column",
        'expected [t_s,]dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad',
        csv="t_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n0,2.0,2.2,0.15,0,0\n")
motions("motions-missing-yaw-column", "drive-01.csv:1: dyaw_rad: missing column",
        csv="dt_s,left_rad,right_rad,dx_m,dy_m\n0.8,2.0,2.2,0.15,0\n")
motions("motions-missing-wheel-column", "drive-01.csv:1: right_rad: missing column",
        csv="dt_s,left_rad,dx_m,dy_m,dyaw_rad\n0.8,2.0,0.15,0,0\n")
motions("motions-dx-without-dy",
        "drive-01.csv:1: dy_m: missing column; give dx_m and dy_m",
        csv="dt_s,left_rad,right_rad,dx_m,dyaw_rad\n0.8,2.0,2.2,0.15,0\n")
motions("motions-dy-without-dx", "drive-01.csv:1: dx_m: missing column",
        csv="dt_s,left_rad,right_rad,dy_m,dyaw_rad\n0.8,2.0,2.2,0.15,0\n")
motions("motions-unknown-column",
        'drive-01.csv:1: header: unknown column "dz_m"',
        csv=MOT_HEADER.replace("\n", ",dz_m\n") + "0,0.8,2.0,2.2,0.15,0,0,0\n")
motions("motions-misspelt-column",
        'drive-01.csv:1: header: unknown column "x_m"',
        csv="dt_s,left_rad,right_rad,x_m,y_m,dyaw_rad\n0.8,2.0,2.2,0.15,0,0\n")
motions("motions-repeated-column",
        'drive-01.csv:1: header: column 8 "dt_s" repeats column 2',
        csv=MOT_HEADER.replace("\n", ",dt_s\n") + "0,0.8,2.0,2.2,0.15,0,0,0.8\n")
motions("motions-one-column-row",
        "drive-01.csv:3: dt_s: missing (row has 1 fields, expected 7)",
        csv=MOT_HEADER + "0,0.8,2.0,2.2,0.15,0.004,0.05\n0.8\n")
motions("motions-extra-field", "drive-01.csv:2: column 8: extra field",
        csv=MOT_HEADER + "0,0.8,2.0,2.2,0.15,0.004,0.05,1\n")
motions("motions-blank-line", "drive-01.csv:3: blank line between rows",
        csv=MOT_HEADER + "0,0.8,2.0,2.2,0.15,0.004,0.05\n\n"
        "0.8,0.8,2.0,2.2,0.15,0.004,0.05\n")
motions("motions-binary", "drive-01.csv:2:", "binary data (0x00)",
        csv=MOT_HEADER + "0,0.8,2.0\x00,2.2,0.15,0.004,0.05\n")
motions("motions-semicolons", "drive-01.csv:1: fields are separated by semicolons",
        csv=MOT.replace(",", ";"))
motions("motions-missing-file", "drive-01.csv: cannot open file",
        IN_MANIFEST, csv=None)
motions("motions-outside", "dataset.yaml: runs[0].motions:",
        "leads outside the dataset directory",
        yaml=mot_manifest(runs=MOT_RUNS.replace("drive-01.csv", "../drive-01.csv")))
motions("motions-mixed-kinds",
        'dataset.yaml: runs[1].motions: "gyro.csv" measures yaw only (no dx_m, '
        'dy_m), runs[0].motions dx_m, dy_m and yaw; all runs of a dataset are '
        'one sensor kind',
        yaml=mot_manifest(runs=MOT_RUNS + "  - id: gyro\n    motions: gyro.csv\n"),
        more={"gyro.csv": "dt_s,left_rad,right_rad,dyaw_rad\n0.8,2.0,2.2,0.05\n"})
motions("motions-run-without-file", "dataset.yaml: runs[0].motions: missing",
        yaml=mot_manifest(runs="runs:\n  - id: drive-01\n"))
motions("motions-run-with-encoders", "dataset.yaml: runs[0].encoders: unknown key",
        yaml=mot_manifest(runs=MOT_RUNS + "    encoders: cw-01.csv\n"))
motions("motions-run-with-end", "dataset.yaml: runs[0].end: unknown key",
        yaml=mot_manifest(runs=MOT_RUNS + "    end: {x_m: 0, y_m: 0}\n"))
motions("motions-in-umbmark", "dataset.yaml: runs[0].motions: unknown key",
        yaml=manifest(runs="runs:\n" + RUN_CW + "    motions: drive-01.csv\n"))
motions("motions-with-side",
        "dataset.yaml: experiment.side_m: only valid for type umbmark",
        yaml=mot_manifest(experiment=MOT_EXP + "  side_m: 1\n"))
motions("motions-robot-missing-wheelbase", "dataset.yaml: robot.wheelbase_m: missing",
        yaml=mot_manifest(robot="robot:\n  wheel_diameter_m: 0.15\n"))
motions("motions-robot-missing-diameter",
        "dataset.yaml: robot.wheel_diameter_m: missing",
        yaml=mot_manifest(robot="robot:\n  wheelbase_m: 0.385\n"))
motions("motions-truth-mount-missing-yaw",
        "dataset.yaml: truth.sensor_mount.yaw_rad: missing",
        yaml=mot_manifest(extra="truth:\n  E_b: 1\n  E_d: 1\n"
                          "  sensor_mount: {x_m: 0.1, y_m: 0}\n"))
motions("motions-truth-mount-not-a-map",
        "dataset.yaml: truth.sensor_mount: expected a map",
        yaml=mot_manifest(extra="truth: {E_b: 1, E_d: 1, sensor_mount: 0.1}\n"))
motions("motions-truth-nan-gyro-bias", "dataset.yaml: truth.gyro_bias_rad_s:",
        yaml=mot_manifest(extra="truth: {E_b: 1, E_d: 1, gyro_bias_rad_s: .nan}\n"))

# --- OptiOdom recordings ---
ID = "202401010000"


def metadata(n="2", l="1.0", ngear="43.7", enc="64", di="0.084,0.084",
             kind="diff", drop=None):
    rows = [("type", kind), ("ngear", ngear), ("encRes", enc), ("Li", "0.2"),
            ("Di", di), ("Thi", ""), ("N", n), ("L", l), ("imarkers", "4,3"),
            ("gt_ti", "1,2"), ("gt_tf", "10,10"), ("odo_ti", "0,0"),
            ("odo_tf", "9,9")]
    return "".join(f"{k},{v},,,\n" if k != "Di" else f"{k},{v},,\n"
                   for k, v in rows if k != drop)


def square_run(clockwise):
    s = -1 if clockwise else 1
    return ("0,0,0,0,0,0\n0.05,0.5,0,0,700,700\n0.1,1,0,0,700,700\n"
            f"0.15,1,{0.5 * s},{1.57 * s},700,700\n"
            f"0.2,1,{s},{1.57 * s},700,700\n"
            f"0.25,0,{s},{3.14 * s},700,700\n"
            f"0.3,0,0,{6.28 * s},700,700\n")


def optiodom(name, *expected, n="2", runs=None, meta=None, extra=None):
    files = {f"{ID}_metadata.csv": meta if meta is not None else metadata(n=n)}
    if runs is None:
        count = int(n)
        runs = {i: square_run(i <= count // 2) for i in range(1, count + 1)}
    for number, text in runs.items():
        files[f"{ID}_run-{number:02d}.csv"] = text
    files.update(extra or {})
    case(name, files, *expected)


optiodom("optiodom-missing-run", f"{ID}_run-04.csv: missing",
         f"{ID}_metadata.csv:7: N = 4", n="4",
         runs={1: square_run(True), 2: square_run(True), 3: square_run(False)})
optiodom("optiodom-extra-run", f"{ID}_run-03.csv: run 3 beyond",
         f"{ID}_metadata.csv:7: N = 2",
         runs={1: square_run(True), 2: square_run(False), 3: square_run(False)})
optiodom("optiodom-short-row",
         f"{ID}_run-01.csv:3: left_counts_per_cycle: missing (row has 5 fields, expected 6)",
         runs={1: square_run(True).replace("0.1,1,0,0,700,700", "0.1,1,0,0,700"),
               2: square_run(False)})
optiodom("optiodom-long-row", f"{ID}_run-02.csv:1: column 7: extra field",
         runs={1: square_run(True),
               2: square_run(False).replace("0,0,0,0,0,0\n", "0,0,0,0,0,0,0\n", 1)})
optiodom("optiodom-non-integer-count",
         f'{ID}_run-02.csv:4: right_counts_per_cycle: expected an integer, got "700.5"',
         runs={1: square_run(True),
               2: square_run(False).replace("0.15,1,0.5,1.57,700,700",
                                            "0.15,1,0.5,1.57,700.5,700")})
optiodom("optiodom-nan-ground-truth",
         f'{ID}_run-01.csv:2: yaw_gt_rad: expected a finite number, got "nan"',
         runs={1: square_run(True).replace("0.05,0.5,0,0,", "0.05,0.5,0,nan,"),
               2: square_run(False)})
optiodom("optiodom-backwards-time",
         f"{ID}_run-01.csv:4: t_s: time does not increase",
         runs={1: square_run(True).replace("0.15,1,", "0.05,1,"),
               2: square_run(False)})
optiodom("optiodom-empty-run-file", f"{ID}_run-02.csv:1: file is empty",
         runs={1: square_run(True), 2: ""})
optiodom("optiodom-single-row-run", f"{ID}_run-01.csv:2: t_s: 1 rows",
         runs={1: "0,0,0,0,0,0\n", 2: square_run(False)})
optiodom("optiodom-binary-run-file", f"{ID}_run-01.csv:1: byte 1: binary data",
         runs={1: "\x00\x01\x02\x03garbage", 2: square_run(False)})
optiodom("optiodom-bad-ngear", f'{ID}_metadata.csv:2: ngear: expected a number, got "x43"',
         meta=metadata(ngear="x43"))
optiodom("optiodom-zero-encres", f'{ID}_metadata.csv:3: encRes: must be positive, got "0"',
         meta=metadata(enc="0"))
optiodom("optiodom-missing-n", f"{ID}_metadata.csv: N: missing row",
         meta=metadata(drop="N"))
optiodom("optiodom-missing-wheelbase", f"{ID}_metadata.csv: Li: missing row",
         meta=metadata(drop="Li"))
optiodom("optiodom-bad-n", f'{ID}_metadata.csv:7: N: expected an integer, got "two"',
         meta=metadata(n="two"))
optiodom("optiodom-one-diameter", f"{ID}_metadata.csv:5: Di: expected 2 values",
         meta=metadata(di="0.084,"))
optiodom("optiodom-not-diff-drive",
         f'{ID}_metadata.csv:1: type: expected "diff" (differential drive), got "omni"',
         meta=metadata(kind="omni"))
optiodom("optiodom-direction-mismatch",
         f"{ID}_run-01.csv: x_gt_m/y_gt_m: the ground truth goes round counter-clockwise",
         "run 1 of 2 is in the CW (first half)",
         runs={1: square_run(False), 2: square_run(True)})
optiodom("optiodom-two-metadata-files", "_metadata.csv: a second metadata file",
         extra={"203001010000_metadata.csv": metadata()})
optiodom("optiodom-tab-separated-run",
         f"{ID}_run-01.csv:1: fields are separated by tabs",
         runs={1: square_run(True).replace(",", "\t"), 2: square_run(False)})
optiodom("optiodom-empty-metadata", f"{ID}_metadata.csv:1: file is empty", meta="")


def main():
    for entry in os.listdir(HERE):
        path = os.path.join(HERE, entry)
        if os.path.isdir(path):
            shutil.rmtree(path)
    for name, (files, expected) in sorted(CASES.items()):
        directory = os.path.join(HERE, name)
        os.makedirs(directory)
        for file_name, text in files.items():
            if text is None:  # The file a case leaves out.
                continue
            if isinstance(text, tuple):  # ("symlink", target)
                os.symlink(text[1], os.path.join(directory, file_name))
                continue
            with open(os.path.join(directory, file_name), "wb") as out:
                out.write(text.encode("latin-1"))
        with open(os.path.join(directory, "expected_error"), "w") as out:
            out.write("\n".join(expected) + "\n")
    print(f"{len(CASES)} cases")


if __name__ == "__main__":
    main()
