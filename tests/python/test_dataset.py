"""odocal.load_dataset, odocal.Robot, odocal.Run, odocal.Dataset: datasets
loaded from files and built from numpy arrays agree with each other and with
the files read back by Python's own csv module."""
import csv
import math

import numpy as np
import pytest

import odocal
from conftest import DATASETS


def read_counts_csv(path):
    """The encoder log read back independently (stdlib csv)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return (np.array([float(r["t_s"]) for r in rows]),
            np.array([int(r["left_ticks"]) for r in rows]),
            np.array([int(r["right_ticks"]) for r in rows]))


def copy_run(run, **overrides):
    """A Run built from another run's arrays."""
    fields = dict(t_s=run.t_s, left_ticks=run.left_ticks,
                  right_ticks=run.right_ticks, end=run.end,
                  ground_truth=run.ground_truth if len(run.ground_truth) else None,
                  commanded=run.commanded)
    fields.update(overrides)
    return odocal.Run(run.id, run.direction, **fields)


def copy_dataset(d, runs=None):
    """A Dataset built in memory from another one's fields and arrays."""
    return odocal.Dataset(
        d.robot, runs if runs is not None else [copy_run(r) for r in d.runs],
        name=d.name, type=d.type, side_m=d.side_m, speed_mps=d.speed_mps,
        dt_s=d.dt_s, position_std_m=d.position_std_m,
        yaw_std_rad=d.yaw_std_rad, counter_bits=d.counter_bits, truth=d.truth)


def test_load_dataset_reads_the_manifest_and_the_logs():
    d = odocal.load_dataset(DATASETS / "sim-noisy-2m")
    assert (d.name, d.type, d.side_m, d.format) == ("sim-noisy-2m", "umbmark", 2.0, "odocal/1")
    assert d.robot == odocal.Robot(0.15, 0.385, 10000)
    assert d.position_std_m == 0.122 and d.yaw_std_rad == 0.01
    assert d.truth == {"E_b": 1.01, "E_d": 0.995, "E_s": 1.0, "diameter_model": "avg"}
    assert [r.id for r in d.runs] == [f"cw-0{i}" for i in range(1, 6)] + \
        [f"ccw-0{i}" for i in range(1, 6)]
    assert len(d) == 10
    for run in d.runs:
        t_s, left, right = read_counts_csv(DATASETS / "sim-noisy-2m" / f"{run.id}.csv")
        np.testing.assert_array_equal(run.t_s, t_s)
        np.testing.assert_array_equal(run.left_ticks, left)
        np.testing.assert_array_equal(run.right_ticks, right)
        assert run.left_ticks.dtype == np.int64
        assert len(run.end) == 3 and not run.commanded


def test_load_dataset_accepts_path_objects_and_optiodom_recordings():
    recording = next((DATASETS / "optiodom" / "circular").iterdir())
    d = odocal.load_dataset(recording)
    assert d.format == "optiodom" and d.type == "trajectories"
    gt = d.runs[0].ground_truth
    assert gt.ndim == 2 and gt.shape[1] == 4 and gt.shape[0] > 10
    # The ground truth starts at the run frame's origin (dataset.h).
    np.testing.assert_allclose(gt[0, 1:], 0.0, atol=1e-12)


def test_load_dataset_of_a_bag_says_what_the_bag_is(tmp_path):
    # The library's detector (odocal/input.h), as calibrate uses it: a bag
    # is named as a bag, by its contents, not "not a dataset directory".
    old = tmp_path / "old"
    old.write_bytes(b"#ROSBAG V1.2\n\x01\x02")
    with pytest.raises(odocal.InputError,
                       match="a ROS 1 bag of a version other than 2.0"):
        odocal.load_dataset(old)
    mcap = tmp_path / "s.mcap"
    mcap.write_bytes(b"\x89MCAP0\r\n....")
    with pytest.raises(odocal.InputError, match="odocal.import_bag"):
        odocal.load_dataset(mcap)


def test_numpy_built_dataset_writes_and_loads_back_unchanged(tmp_path):
    loaded = odocal.load_dataset(DATASETS / "sim-noisy-2m")
    built = copy_dataset(loaded)
    built.write(str(tmp_path / "copy"))
    again = odocal.load_dataset(tmp_path / "copy")
    assert again.name == loaded.name and again.robot == loaded.robot
    assert again.truth == loaded.truth
    for a, b in zip(again.runs, loaded.runs):
        assert (a.id, a.direction, a.end) == (b.id, b.direction, b.end)
        np.testing.assert_array_equal(a.t_s, b.t_s)
        np.testing.assert_array_equal(a.left_ticks, b.left_ticks)
        np.testing.assert_array_equal(a.right_ticks, b.right_ticks)


def test_wheel_angles_become_the_counts_they_were_made_from():
    loaded = odocal.load_dataset(DATASETS / "sim-paper-4m")
    cpr = loaded.robot.counts_per_rev
    runs = [odocal.Run(r.id, r.direction, t_s=r.t_s,
                       left_rad=r.left_ticks * 2 * math.pi / cpr,
                       right_rad=r.right_ticks * 2 * math.pi / cpr, end=r.end)
            for r in loaded.runs]
    built = copy_dataset(loaded, runs)
    for a, b in zip(built.runs, loaded.runs):
        np.testing.assert_array_equal(a.left_ticks, b.left_ticks)
        np.testing.assert_array_equal(a.right_ticks, b.right_ticks)


def test_a_umbmark_run_without_a_log_drove_the_commanded_square():
    robot = odocal.Robot(0.15, 0.385, 10000)
    d = odocal.Dataset(robot, [odocal.Run("cw-1", "cw", end=(0.0, 0.0)),
                               odocal.Run("ccw-1", "ccw", end=(0.0, 0.0))],
                       side_m=2.0)
    for run in d.runs:
        assert run.commanded and len(run.t_s) > 10
        # Dead reckoning with the nominal robot (midpoint rule) closes the
        # square: within 1 mm (counts are rounded to whole ticks per sample).
        x = y = yaw = 0.0
        per_tick = math.pi * robot.wheel_diameter_left_m / robot.counts_per_rev
        for dl, dr in zip(np.diff(run.left_ticks), np.diff(run.right_ticks)):
            ds = 0.5 * (dl + dr) * per_tick
            dyaw = (dr - dl) * per_tick / robot.wheelbase_m
            x += ds * math.cos(yaw + 0.5 * dyaw)
            y += ds * math.sin(yaw + 0.5 * dyaw)
            yaw += dyaw
        assert math.hypot(x, y) < 1e-3
        assert abs(abs(yaw) - 2 * math.pi) < 1e-3
        assert (yaw < 0) == (run.direction == "cw")


@pytest.mark.parametrize("make, message", [
    (lambda: odocal.Run("a", "up"), 'run a: direction: expected cw, ccw or none, got "up"'),
    (lambda: odocal.Run("a", t_s=[0, 1], left_ticks=[0, 1.5], right_ticks=[0, 1]),
     "run a: left_ticks[1]: not an integer count below 2^53: 1.5"),
    (lambda: odocal.Run("a", t_s=[0, 0], left_ticks=[0, 1], right_ticks=[0, 1]),
     "run a: t_s[1]: time does not increase"),
    (lambda: odocal.Run("a", t_s=[0, 1], left_ticks=[0], right_ticks=[0, 1]),
     "run a: t_s, left_ticks and right_ticks differ in length"),
    (lambda: odocal.Run("a", end=(1.0,)), "run a: end: expected (x_m, y_m) or (x_m, y_m, yaw_rad)"),
    (lambda: odocal.Run("a", ground_truth=np.zeros((3, 3))),
     "run a: ground_truth: expected an (N, 4) array of t_s, x_m, y_m, yaw_rad"),
    (lambda: odocal.Dataset(odocal.Robot(0.15, -1, 10000), [odocal.Run("a", "cw")], side_m=1),
     "robot: wheelbase_m"),
    (lambda: odocal.Dataset(odocal.paper_robot(), [odocal.Run("a", "cw")]),
     "side_m: a UMBmark dataset needs a positive square side"),
    (lambda: odocal.Dataset(odocal.paper_robot(), [odocal.Run("a", "cw"), odocal.Run("a", "ccw")],
                            side_m=1), "run a: duplicate id"),
    (lambda: odocal.Dataset(odocal.paper_robot(), [odocal.Run("a")]), "run a:"),
])
def test_invalid_arrays_raise_input_error_naming_the_run_and_field(make, message):
    with pytest.raises(odocal.InputError) as caught:
        make()
    assert str(caught.value).startswith(message)
    assert "\n" not in str(caught.value)
    assert isinstance(caught.value, odocal.Error)


def test_datasets_are_read_only():
    d = odocal.load_dataset(DATASETS / "sim-paper-4m")
    with pytest.raises(AttributeError):
        d.side_m = 3.0
    assert d.supported_methods()[-1] == "refined"
    assert "umbmark" in d.supported_methods()


def test_a_robot_is_always_stated_and_paper_robot_names_the_papers():
    with pytest.raises(TypeError):
        odocal.Robot()
    # Seed paper, experiments: 150 mm wheels, 385 mm wheelbase, 10 000 pulses/rev.
    assert odocal.paper_robot() == odocal.Robot(0.150, 0.385, 10000)
    with pytest.raises(odocal.InputError, match="robot: never set"):
        odocal.Dataset(odocal.Robot(0, 0, 0), [odocal.Run("a", "cw")], side_m=1)
