"""Builds the odocal Python package with the project's CMake, for `pip install .`.

The extension odocal._odocal is the CMake target odocal_python
(python/CMakeLists.txt), configured with the tests, the command and the
benchmarks off and built for the interpreter that runs pip; the pure-Python
files come from python/odocal/. The version is the CMake project's.
Environment: ODOCAL_JOBS (parallel compile jobs, default the CPU count),
ODOCAL_PIP_BUILD_BASE (setuptools' build directory, default build/pip, beside
CMake's own build/), CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache; read by CMake).
"""

import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    """The VERSION of project(odocal ...) in CMakeLists.txt."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(odocal VERSION ([0-9.]+)", text)
    if match is None:
        raise RuntimeError("CMakeLists.txt: no 'project(odocal VERSION x.y.z'")
    return match.group(1)


class CMakeBuild(build_ext):
    """Configures the project in build_temp/cmake and builds odocal_python."""

    def build_extension(self, ext):
        cmake_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
        jobs = os.environ.get("ODOCAL_JOBS") or str(os.cpu_count() or 1)
        subprocess.run(
            ["cmake", "-S", str(ROOT), "-B", str(cmake_dir),
             "-DCMAKE_BUILD_TYPE=Release",
             "-DODOCAL_BUILD_TESTS=OFF", "-DODOCAL_BUILD_APPS=OFF",
             "-DODOCAL_BUILD_BENCHMARKS=OFF", "-DODOCAL_PYTHON=ON",
             f"-DPython3_EXECUTABLE={sys.executable}"],
            check=True)
        subprocess.run(["cmake", "--build", str(cmake_dir), "--target", "odocal_python",
                        "-j", jobs], check=True)
        built = sorted((cmake_dir / "python" / "odocal").glob("_odocal*.so"))
        if len(built) != 1:
            raise RuntimeError(f"{cmake_dir}/python/odocal: expected one _odocal*.so, "
                               f"found {[p.name for p in built]}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    version=project_version(),
    packages=["odocal"],
    package_dir={"odocal": "python/odocal"},
    package_data={"odocal": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("odocal._odocal", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.environ.get("ODOCAL_PIP_BUILD_BASE", "build/pip")},
             "egg_info": {"egg_base": os.environ.get("ODOCAL_PIP_BUILD_BASE", "build/pip")}},
    zip_safe=False,
)
