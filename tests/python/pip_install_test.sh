#!/usr/bin/env bash
# `pip install .` (pyproject.toml, setup.py) into a fresh virtual environment
# made with --system-site-packages (Debian's numpy, setuptools, wheel and
# pybind11), offline (--no-index, --no-build-isolation), then, from outside the
# source tree, imports the installed package and checks it:
#   - it is the venv's copy, with the CMake project's version;
#   - a noise-free simulated square with known errors (E_b 0.99, E_d 1.006) is
#     recovered by the refinement to 1e-6 (the tolerance of the bag tests on
#     the same noise-free data: the solver's, far below any real estimate);
#   - the bundled datasets/sim-noisy-2m gives exactly the JSON the built
#     `odocal calibrate --json` writes (the same library, installed by pip).
# setuptools' build directory is BUILD_BASE, kept between runs like the
# default build/pip of a user's `pip install .`: the first run compiles the
# library once more, later runs only what changed.
# Usage: pip_install_test.sh SOURCE_DIR ODOCAL_BINARY BUILD_BASE
set -euo pipefail
src=$1
odocal=$2
build_base=$3
python=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$python" -m venv --system-site-packages "$tmp/venv"
ODOCAL_PIP_BUILD_BASE="$build_base" ODOCAL_JOBS="${ODOCAL_JOBS:-2}" \
  "$tmp/venv/bin/python" -m pip install --no-index --no-build-isolation --quiet "$src"
"$odocal" calibrate "$src/datasets/sim-noisy-2m" --json="$tmp/cli.json" >/dev/null

cd "$tmp"
"$tmp/venv/bin/python" - "$src" "$tmp" <<'PY'
import json
import pathlib
import re
import sys

import odocal

src, tmp = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
where = pathlib.Path(odocal.__file__).resolve()
assert where.is_relative_to(tmp / "venv"), f"imported {where}, not the venv's copy"
version = re.search(r"project\(odocal VERSION ([0-9.]+)",
                    (src / "CMakeLists.txt").read_text()).group(1)
assert odocal.__version__ == version, (odocal.__version__, version)

TOLERANCE = 1e-6  # noise-free data: the solver's tolerance (see the header)
sim = odocal.simulate(e_b=0.99, e_d=1.006, side_m=2.0, runs_per_direction=2,
                      endpoint_std_m=0.0, slip_std=0.0, seed=1)
refined = odocal.calibrate(sim, methods=["refined"])["refined"]
assert abs(refined.e_b - 0.99) < TOLERANCE, refined.e_b
assert abs(refined.e_d - 1.006) < TOLERANCE, refined.e_d

result = odocal.calibrate(odocal.load_dataset(src / "datasets/sim-noisy-2m"))
assert result.to_json() + "\n" == (tmp / "cli.json").read_text(), "differs from the CLI"
print(f"pip install: odocal {odocal.__version__} in {where.parent}: "
      f"E_b {refined.e_b:.9f}, E_d {refined.e_d:.9f}; sim-noisy-2m equals the CLI's JSON")
PY
