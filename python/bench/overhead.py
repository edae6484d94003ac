"""The overhead of a Python odocal.calibrate call against the C++ call on
the same dataset (docs/python.md). Run from the repository root:

    cmake --build build --target odocal_calibrate_timing
    PYTHONPATH=build/python /usr/bin/python3 python/bench/overhead.py

Prints, per method list, the median wall time of Calibrate in C++
(build/python/bench/odocal_calibrate_timing), of odocal.calibrate in Python,
their difference, and the median time of Result.to_dict().
"""
import statistics
import subprocess
import sys
import time

import odocal

DATASET = "datasets/sim-paper-4m"
REPEATS = 200


def median_us(call, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append((time.perf_counter() - start) * 1e6)
    return statistics.median(times)


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/python/bench/odocal_calibrate_timing"
    dataset = odocal.load_dataset(DATASET)
    print(f"{DATASET}, median of {REPEATS} calls, microseconds")
    print("methods            C++    Python  overhead  to_dict")
    for methods in ["umbmark", "umbmark,refined"]:
        cpp = float(subprocess.run([binary, DATASET, methods, str(REPEATS)],
                                   capture_output=True, text=True, check=True).stdout)
        python = median_us(lambda: odocal.calibrate(dataset, methods), REPEATS)
        result = odocal.calibrate(dataset, methods)
        to_dict = median_us(result.to_dict, REPEATS)
        print(f"{methods:<16} {cpp:7.1f} {python:8.1f} {python - cpp:8.1f} {to_dict:8.1f}")


if __name__ == "__main__":
    main()
