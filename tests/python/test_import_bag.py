"""odocal.import_bag (docs/python.md): ROS recordings written by others' code
(tests/bag/fixtures: @mcap/core and @foxglove/rosmsg2-serialization under
node, Python's sqlite3) from a session laid out by
tests/ros/fixtures/session_spec.py (its own kinematics for the true poses),
read into a Dataset that calibrates to the errors `odocal simulate`
injected."""
import shutil
import subprocess

import pytest

import odocal
from conftest import SOURCE_DIR, run_cli

FIXTURES = SOURCE_DIR / "tests" / "bag" / "fixtures"
SPEC = SOURCE_DIR / "tests" / "ros" / "fixtures" / "session_spec.py"
TRUE_E_B, TRUE_E_D = 0.99, 1.006
# float32 travel: each cumulative angle (<= 430 rad) is rounded by at most
# 2^-24 * 512 = 3e-5 rad; the heading error that makes (<= 1.2e-5 rad, not
# accumulating) moves E_b and E_d by about 2e-6 over a square's turn.
FLOAT32_TOLERANCE = 1e-5

CONFIG = """bags: [robot_bag, mocap.mcap]
robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, skid_steer: true}
experiment: {type: umbmark, side_m: 2}
wheels: {source: angle, topic: /vendor/driver_states,
         left_field: 'drivers[0].measured_travel',
         right_field: 'drivers[1].measured_travel'}
ground_truth: {source: pose, topic: /mocap/robot/pose, clock_offset_s: 1.38,
               mount: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}}
"""


def run(*args):
    subprocess.run([str(a) for a in args], check=True, capture_output=True)


@pytest.fixture(scope="module")
def two_recordings(tmp_path_factory):
    """The wheels (float32 radians) in a rosbag2 sqlite3 recording, the
    mocap (header clock 1.38 s ahead) in an MCAP file; the config."""
    node = shutil.which("node") or shutil.which("nodejs")
    if node is None:
        pytest.fail("node is not installed (scripts/setup installs it)")
    d = tmp_path_factory.mktemp("two_recordings")
    code, _, err = run_cli("simulate", f"--out={d / 'sim'}", "--side_m=2",
                           "--runs_per_direction=2", f"--e_b={TRUE_E_B}",
                           f"--e_d={TRUE_E_D}")
    assert code == 0, err
    run("/usr/bin/python3", SPEC, d / "sim", d / "wheels.json",
        "--wheels=angle32", f"--truth_out={d / 'mocap.json'}",
        "--truth_clock_s=1.38")
    run(node, FIXTURES / "write_cdr.js", d / "wheels.json", d / "cdr.json")
    run("/usr/bin/python3", FIXTURES / "write_ros2_sqlite.py", d / "cdr.json",
        d / "robot_bag", f"--node={node}", "--schema=jazzy")
    run(node, FIXTURES / "write_mcap.js", d / "mocap.json", d / "mocap.mcap")
    (d / "import.yaml").write_text(CONFIG)
    return d


def test_import_bag_reads_the_configs_bags(two_recordings):
    d = two_recordings
    dataset = odocal.import_bag(None, d / "import.yaml")
    assert isinstance(dataset, odocal.Dataset)
    assert dataset.name == "robot_bag"
    assert [run.id for run in dataset.runs] == [
        "run-01", "run-02", "run-03", "run-04"]
    assert dataset.robot.counts_per_rev == 2.0 ** 20
    assert dataset.skid_steer
    assert dataset.ground_truth_sensor == {
        "mount": {"x_m": 0.0, "y_m": 0.0, "yaw_rad": 0.0},
        "clock_offset_s": 0.0}  # Applied at import: the wheels' clock.
    result = odocal.calibrate(dataset, ["refined"])
    assert result["refined"].e_b == pytest.approx(TRUE_E_B,
                                                  abs=FLOAT32_TOLERANCE)
    assert result["refined"].e_d == pytest.approx(TRUE_E_D,
                                                  abs=FLOAT32_TOLERANCE)


def test_import_bag_takes_paths_that_replace_the_configs(two_recordings):
    d = two_recordings
    both = odocal.import_bag([d / "robot_bag", str(d / "mocap.mcap")],
                             d / "import.yaml")
    assert len(both.runs) == 4
    # The same ends as through the config's bags, from the same messages.
    via_config = odocal.import_bag(None, d / "import.yaml")
    assert [a.end for a in both.runs] == [b.end for b in via_config.runs]
    # The robot's bag alone has no mocap: the CLI's one-line message.
    with pytest.raises(odocal.InputError, match="0 messages on /mocap/robot/pose"):
        odocal.import_bag(d / "robot_bag", d / "import.yaml")


def test_import_bag_equals_the_cli_import(two_recordings, tmp_path):
    d = two_recordings
    out = tmp_path / "imported"
    code, _, err = run_cli("import", f"--config={d / 'import.yaml'}",
                           f"--out={out}")
    assert code == 0, err
    loaded = odocal.load_dataset(out)
    imported = odocal.import_bag(None, d / "import.yaml")
    assert loaded.skid_steer and imported.skid_steer
    assert loaded.ground_truth_sensor == imported.ground_truth_sensor
    # dataset.yaml holds %.17g: the ends read back bit for bit.
    assert [a.end for a in loaded.runs] == [b.end for b in imported.runs]


def test_import_bag_errors_are_input_errors(two_recordings, tmp_path):
    d = two_recordings
    bad = tmp_path / "bad.yaml"
    bad.write_text(CONFIG.replace("clock_offset_s: 1.38",
                                  "clock_offset_s: soon"))
    with pytest.raises(odocal.InputError,
                       match=r"ground_truth.clock_offset_s: expected estimate"):
        odocal.import_bag(None, bad)
    nobags = tmp_path / "nobags.yaml"
    nobags.write_text(CONFIG.replace("bags: [robot_bag, mocap.mcap]\n", ""))
    with pytest.raises(odocal.InputError,
                       match="bags: missing: give paths or list"):
        odocal.import_bag(None, nobags)
    with pytest.raises(odocal.InputError):
        odocal.import_bag(tmp_path / "missing.mcap", d / "import.yaml")
