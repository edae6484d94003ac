"""ctest cluster.dask: examples/dask/odocal_dask.py on a distributed
LocalCluster with two worker processes, against one `odocal batch`.

Usage: dask_test.py ODOCAL SOURCE_DIR
Exit: 0 pass, 1 fail, 77 skipped (`distributed` cannot be imported).
"""

import json
import os
import subprocess
import sys
import tempfile
import time

SKIP = 77
ROBOTS = 10
BROKEN_AT = 4  # the manifest position of a dataset that cannot be read


def check(condition, message):
    if not condition:
        print(f"FAIL: {message}", file=sys.stderr)
        sys.exit(1)


def make_fleet(odocal, work):
    """ROBOTS simulated robots named robot-K with known errors, and one broken
    dataset; returns the manifest's paths (relative to `work`)."""
    paths = []
    os.makedirs(os.path.join(work, "fleet"))
    for k in range(ROBOTS):
        path = f"fleet/robot-{k}"
        subprocess.run([odocal, "simulate", f"--out={path}", f"--name=robot-{k}",
                        "--runs_per_direction=3", f"--e_b={0.98 + 0.004 * k:.4f}",
                        f"--e_d={1.01 - 0.002 * k:.4f}", "--endpoint_std_m=0.002",
                        f"--seed={k + 1}"], cwd=work, check=True,
                       capture_output=True)
        paths.append(path)
    os.makedirs(os.path.join(work, "fleet", "broken"))
    with open(os.path.join(work, "fleet/broken/dataset.yaml"), "w") as broken:
        broken.write("not: [valid\n")
    paths.insert(BROKEN_AT, "fleet/broken")
    with open(os.path.join(work, "fleet.txt"), "w") as manifest:
        manifest.write("# the test fleet\n" + "\n".join(paths) + "\n")
    return paths


def single_batch(odocal, work):
    run = subprocess.run([odocal, "batch", "--manifest=fleet.txt", "--jsonl=single.jsonl"],
                         cwd=work, capture_output=True, text=True, check=False)
    check(run.returncode == 4, f"single batch exited {run.returncode}, expected 4: {run.stderr}")
    with open(os.path.join(work, "single.jsonl"), encoding="utf-8") as single:
        return single.read().splitlines()


def main():
    odocal, source = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    try:
        from distributed import Client, LocalCluster
    except ImportError as error:
        print(f"SKIP: cannot import distributed ({error}); Debian package "
              "python3-distributed (scripts/setup)", file=sys.stderr)
        return SKIP
    sys.path.insert(0, os.path.join(source, "examples", "dask"))
    import odocal_dask

    with tempfile.TemporaryDirectory(prefix="odocal-dask-test.") as work:
        paths = make_fleet(odocal, work)
        check(odocal_dask.read_manifest(os.path.join(work, "fleet.txt")) == paths,
              "read_manifest does not give the manifest's paths")
        single = single_batch(odocal, work)
        check(len(single) == len(paths), f"single batch wrote {len(single)} lines")
        expected = [json.loads(line) for line in single]

        started = time.monotonic()
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=":0") as cluster, \
                Client(cluster) as client:
            for chunk_size in (1, 3):
                lines = odocal_dask.calibrate_fleet_lines(
                    client, paths, odocal=odocal, chunk_size=chunk_size, cwd=work)
                check(lines == single,
                      f"chunk_size={chunk_size}: lines differ from the single batch")
                records = odocal_dask.calibrate_fleet(
                    client, paths, odocal=odocal, chunk_size=chunk_size, cwd=work)
                check(records == expected,
                      f"chunk_size={chunk_size}: parsed records differ from the single batch")
            # Input order, checked by the names given to the simulated robots.
            names = [r["dataset"] for r in records]
            check(records[BROKEN_AT].get("input") == "fleet/broken" and
                  names[BROKEN_AT] == "broken" and "error" in records[BROKEN_AT],
                  f"record {BROKEN_AT} is not the broken dataset's failure: {records[BROKEN_AT]}")
            del names[BROKEN_AT]
            check(names == [f"robot-{k}" for k in range(ROBOTS)], f"out of order: {names}")

            # A chunk that cannot run at all: failure records, not exceptions.
            missing = odocal_dask.calibrate_fleet(
                client, paths[:3], odocal=os.path.join(work, "no-such-odocal"), chunk_size=2,
                cwd=work)
            check([r["input"] for r in missing] == paths[:3] and
                  all("cannot run" in r["error"] for r in missing),
                  f"a missing binary did not give one failure record per path: {missing}")

            # The command line writes the file a single batch writes (its
            # relative manifest paths resolved in the current directory).
            os.chdir(work)
            status = odocal_dask.main([
                f"--scheduler={cluster.scheduler_address}",
                f"--manifest={os.path.join(work, 'fleet.txt')}",
                f"--jsonl={os.path.join(work, 'dask.jsonl')}", f"--odocal={odocal}",
                "--chunk_size=2"
            ])
            check(status == 4, f"odocal_dask main exited {status}, expected 4")
            with open(os.path.join(work, "dask.jsonl"), "rb") as dask_out, \
                    open(os.path.join(work, "single.jsonl"), "rb") as single_out:
                check(dask_out.read() == single_out.read(),
                      "odocal_dask --jsonl differs from the single batch byte for byte")
        elapsed = time.monotonic() - started
        os.chdir("/")
    print(f"PASS: {len(paths)} datasets on a LocalCluster of 2 worker processes, chunk sizes "
          f"1, 2, 3: equal to one odocal batch; {elapsed:.1f} s with the cluster up")
    return 0


if __name__ == "__main__":
    sys.exit(main())
