"""Shared fixtures of the Python tests (docs/python.md, docs/testing.md).

ctest sets PYTHONPATH to the build tree's python/ folder, ODOCAL_BINARY to
the built `odocal` and ODOCAL_SOURCE_DIR to the repository.
"""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("ODOCAL_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DATASETS = SOURCE_DIR / "datasets"
BAD_CORPUS = SOURCE_DIR / "tests" / "data" / "bad"


def bundled_datasets():
    """Every bundled dataset directory: the simulated ones and each OptiOdom
    recording (a folder holding a *_metadata.csv)."""
    found = [DATASETS / "sim-paper-4m", DATASETS / "sim-noisy-2m"]
    found += sorted(p.parent for p in (DATASETS / "optiodom").rglob("*_metadata.csv"))
    return found


def run_cli(*args):
    """Runs the built odocal binary; returns (exit code, stdout, stderr)."""
    binary = os.environ.get("ODOCAL_BINARY")
    if not binary:
        pytest.fail("ODOCAL_BINARY is not set (run the tests with ctest)")
    done = subprocess.run([binary, *map(str, args)], capture_output=True,
                          text=True, check=False)
    return done.returncode, done.stdout, done.stderr


def cli_result_json(dataset_dir, tmp_path, *flags):
    """The result JSON `odocal calibrate DIR --json=FILE` writes, as text."""
    out = tmp_path / "result.json"
    code, _, err = run_cli("calibrate", dataset_dir, f"--json={out}", *flags)
    assert code == 0, err
    return out.read_text()


@pytest.fixture
def noisy_dataset_dir():
    return DATASETS / "sim-noisy-2m"
