"""odocal.simulate reproduces the bundled simulated datasets from their
documented commands (datasets/README.md) and writes what `odocal simulate`
writes; odocal.design_track gives the JSON of `odocal design-track`."""
import filecmp
import json

import numpy as np
import pytest

import odocal
from conftest import DATASETS, run_cli

# datasets/README.md: the commands that wrote the bundled datasets.
NOISY_2M = dict(name="sim-noisy-2m", side_m=2, runs_per_direction=5, e_b=1.01,
                e_d=0.995, slip_std=0.002, endpoint_std_m=0.122,
                yaw_std_rad=0.01, seed=7)
NOISY_2M_FLAGS = ["--name=sim-noisy-2m", "--side_m=2", "--runs_per_direction=5",
                  "--e_b=1.01", "--e_d=0.995", "--slip_std=0.002",
                  "--endpoint_std_m=0.122", "--yaw_std_rad=0.01", "--seed=7"]
# The ends may move by floating-point reassociation in the simulator, ~1e-15
# m on ~1 m values (tests/apps/info_cli_test.cc); 1e-12 m leaves room for
# that and nothing else. Counts are integers: exact.
kEndTolerance_m = 1e-12


def test_simulate_reproduces_the_bundled_noisy_dataset():
    simulated = odocal.simulate(**NOISY_2M)
    bundled = odocal.load_dataset(DATASETS / "sim-noisy-2m")
    assert simulated.truth == bundled.truth
    assert simulated.position_std_m == bundled.position_std_m
    for s, b in zip(simulated.runs, bundled.runs, strict=True):
        assert s.id == b.id
        np.testing.assert_array_equal(s.left_ticks, b.left_ticks)
        np.testing.assert_array_equal(s.right_ticks, b.right_ticks)
        np.testing.assert_allclose(s.end, b.end, rtol=0, atol=kEndTolerance_m)


def test_simulate_writes_the_files_the_cli_writes(tmp_path):
    odocal.simulate(**NOISY_2M).write(str(tmp_path / "py"))
    code, _, err = run_cli("simulate", f"--out={tmp_path / 'cli'}", *NOISY_2M_FLAGS)
    assert code == 0, err
    cmp = filecmp.dircmp(tmp_path / "py", tmp_path / "cli")
    assert sorted(cmp.common_files) == sorted(p.name for p in (tmp_path / "cli").iterdir())
    _, mismatch, errors = filecmp.cmpfiles(tmp_path / "py", tmp_path / "cli",
                                           cmp.common_files, shallow=False)
    assert mismatch == [] and errors == []


def test_simulate_usage_error_carries_the_cli_message():
    with pytest.raises(odocal.UsageError) as caught:
        odocal.simulate(side_m=-1.0)
    code, _, err = run_cli("simulate", "--out=/nonexistent/never", "--side_m=-1")
    assert code == 2
    assert err.splitlines()[0] == "odocal: " + str(caught.value)
    with pytest.raises(odocal.UsageError):
        odocal.simulate(diameter_model="middle")


def test_design_track_gives_the_cli_json(tmp_path):
    design = odocal.design_track(sides_m=[1.0, 2.0], trials=20, seed=5,
                                 methods=["umbmark", "coupled"], jobs=2)
    out = tmp_path / "design.json"
    code, _, err = run_cli("design-track", "--sides_m=1,2", "--trials=20",
                           "--seed=5", "--methods=umbmark,coupled", "--jobs=1",
                           f"--json={out}")
    assert code == 0, err
    # The result does not depend on the number of jobs (track_design.h): 2
    # here, 1 for the CLI.
    assert design.to_dict() == json.loads(out.read_text())
    assert set(design.recommended) == {"umbmark", "coupled"}
    assert all(side in (1.0, 2.0) for side in design.recommended.values())
    assert "umbmark" in design.table() and design.svg().startswith("<")


def test_design_track_errors_follow_the_cli():
    with pytest.raises(odocal.UsageError):
        odocal.design_track(noise="linear:-1", trials=2)
    with pytest.raises(odocal.UsageError):
        odocal.design_track(sides_m=[], trials=2)
    with pytest.raises(odocal.InputError) as caught:
        odocal.design_track(noise="table:/nonexistent/noise.csv", trials=2)
    code, _, err = run_cli("design-track", "--noise=table:/nonexistent/noise.csv",
                           "--trials=2")
    assert code == 3
    assert err.splitlines()[0] == "odocal: " + str(caught.value)
