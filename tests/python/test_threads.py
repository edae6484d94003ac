"""Calibrations release the GIL and are safe from several Python threads:
concurrent calls on one shared Dataset give the sequential answers, and a
pure-Python thread keeps running while a solve is in C++."""
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import odocal
from conftest import bundled_datasets


def long_solve():
    """A dataset whose refinement takes well over 0.1 s: 10 squares of 4 m at
    2.5 kHz (200 000 samples a run; at 1 kHz the refinement took 0.09 s on
    this machine once loading and refining got faster), every count jittered
    by -1, 0 or +1 so that no two samples merge into one arc, with the
    simulated ends."""
    simulated = odocal.simulate(side_m=4.0, dt_s=0.0004, endpoint_std_m=0.01,
                                seed=3)
    rng = np.random.default_rng(3)
    runs = []
    for run in simulated.runs:
        def jittered(ticks):
            return ticks + np.concatenate(
                ([0], rng.integers(-1, 2, len(ticks) - 1)))
        runs.append(odocal.Run(run.id, run.direction, t_s=run.t_s,
                               left_ticks=jittered(run.left_ticks),
                               right_ticks=jittered(run.right_ticks),
                               end=run.end))
    return odocal.Dataset(simulated.robot, runs, side_m=4.0,
                          position_std_m=0.01)


def test_concurrent_calibrations_of_shared_datasets_match_sequential_ones():
    datasets = [odocal.load_dataset(p) for p in bundled_datasets()[:4]]
    expected = [odocal.calibrate(d).to_dict() for d in datasets]
    jobs = [datasets[i % len(datasets)] for i in range(16)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda d: odocal.calibrate(d).to_dict(), jobs))
    for i, result in enumerate(results):
        assert result == expected[i % len(datasets)]


def test_the_gil_is_released_while_calibrating():
    dataset = long_solve()
    stop = threading.Event()
    ticks = [0]

    def count():
        while not stop.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        # The counter's rate while this thread sleeps (without the GIL).
        start, t0 = ticks[0], time.perf_counter()
        time.sleep(0.2)
        rate = (ticks[0] - start) / (time.perf_counter() - t0)
        start, t0 = ticks[0], time.perf_counter()
        odocal.calibrate(dataset, ["refined"])
        call_s = time.perf_counter() - t0
        share = (ticks[0] - start) / call_s / rate
    finally:
        stop.set()
        counter.join()
    # Held for the call, the GIL would leave the counter at most one switch
    # interval (5 ms, sys.getswitchinterval()) at each end of the call: a
    # share of at most 2 x 5 ms / call_s. Released, the counter runs through
    # the call (on a loaded 2-core machine, some of it).
    held_share = 2 * sys.getswitchinterval() / call_s
    assert call_s > 0.1, "the solve is too short to tell"
    assert share > max(0.3, 3 * held_share), (share, call_s)
