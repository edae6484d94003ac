"""odocal on a Dask `distributed` cluster (docs/fleet.md "Dask").

Maps the calibration of many datasets over Dask futures: the paths are cut
into chunks, every chunk is one `odocal batch --jsonl=- --jobs=1 PATH...` on
a worker, and the results come back in input order, one per path, each
exactly the line that a single `odocal batch` over all the paths writes for
that path (a result object, odocal-result/1, or
{"input":PATH,"dataset":NAME,"error":MSG}).

A chunk that cannot be calibrated as a whole (the binary missing, killed, an
exit status other than 0 or 4, output that is not one JSON line per path, a
worker lost) is not an exception either: every path in it gets a failure
record {"input":PATH,"dataset":NAME,"error":MSG} naming what happened, and the other
chunks go on.

The workers run the `odocal` binary (it and the datasets must be visible on
every worker; relative paths are resolved in `cwd`, by default the client's
working directory). Once the Python package lands, `odocal.calibrate` can
replace the subprocess in `_calibrate_chunk`.

    from distributed import Client
    import odocal_dask
    client = Client("scheduler:8786")
    results = odocal_dask.calibrate_fleet(client, paths, odocal="/usr/bin/odocal")
    for r in results:
        print(r["dataset"], r.get("error") or r["estimates"]["umbmark"]["E_b"])

Command line (writes the JSONL file that `odocal batch` would write):

    python3 odocal_dask.py --scheduler=ADDR --manifest=fleet.txt --jsonl=fleet.jsonl
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

__all__ = ["calibrate_fleet", "calibrate_fleet_lines", "read_manifest"]


def _failure(path, message):
    """The failure record of `odocal batch` for `path`, as one compact line."""
    name = os.path.basename(os.path.normpath(path))
    return json.dumps({"input": path, "dataset": name, "error": message},
                      ensure_ascii=False, separators=(",", ":"))


def _calibrate_chunk(paths, odocal, args, cwd, timeout_s):
    """Runs one `odocal batch` over `paths` on a worker: one line per path."""
    command = [odocal, "batch", "--jsonl=-", "--jobs=1", *args, *paths]
    try:
        run = subprocess.run(command, cwd=cwd, capture_output=True, text=True,
                             timeout=timeout_s, check=False)
    except (OSError, subprocess.SubprocessError) as error:
        return [_failure(p, f"cannot run {odocal}: {error}") for p in paths]
    lines = run.stdout.splitlines()
    if run.returncode in (0, 4) and len(lines) == len(paths):
        try:
            for line in lines:
                json.loads(line)
            return lines
        except ValueError:
            pass
    stderr = run.stderr.strip().splitlines()
    why = stderr[-1] if stderr else "no message"
    return [
        _failure(p, f"odocal batch exited {run.returncode} with {len(lines)} "
                 f"lines for {len(paths)} datasets: {why}") for p in paths
    ]


def calibrate_fleet_lines(client, paths, *, odocal="odocal", args=(),
                          chunk_size=1, cwd=None, timeout_s=None):
    """Calibrates `paths` on the cluster of `client`; returns one JSON line
    (str, no newline) per path, in the order of `paths`.

    odocal:     the binary, as the workers find it (a path or a name on PATH).
    args:       more `odocal batch` flags (e.g. ["--methods=umbmark"]).
    chunk_size: paths per task (one process each); >= 1.
    cwd:        where relative paths are resolved on the workers (default:
                this process's working directory).
    timeout_s:  seconds one chunk may take before its paths fail (None: no
                limit).
    """
    if chunk_size < 1:
        raise ValueError(f"chunk_size must be >= 1, got {chunk_size}")
    paths = [os.fspath(p) for p in paths]
    cwd = os.getcwd() if cwd is None else os.fspath(cwd)
    chunks = [paths[k:k + chunk_size] for k in range(0, len(paths), chunk_size)]
    futures = client.map(_calibrate_chunk, chunks, odocal=odocal,
                         args=list(args), cwd=cwd, timeout_s=timeout_s,
                         pure=False)
    lines = []
    for chunk, future in zip(chunks, futures):
        try:
            lines.extend(future.result())
        except Exception as error:  # noqa: BLE001 - a lost worker, a cancel
            lines.extend(
                _failure(p, f"dask task failed: {type(error).__name__}: {error}")
                for p in chunk)
    return lines


def calibrate_fleet(client, paths, **options):
    """Like calibrate_fleet_lines, the lines parsed: one dict per path."""
    return [json.loads(line) for line in calibrate_fleet_lines(client, paths, **options)]


def read_manifest(path):
    """The dataset paths of a manifest, read like `odocal batch --manifest`:
    blanks around a line trimmed, blank lines and lines starting with # left
    out."""
    with open(path, encoding="utf-8") as manifest:
        stripped = (line.strip() for line in manifest)
        return [line for line in stripped if line and not line.startswith("#")]


def _write_atomically(path, lines):
    directory = os.path.dirname(os.path.abspath(path))
    handle, temporary = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp.",
                                         dir=directory)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            out.writelines(line + "\n" for line in lines)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scheduler", required=True,
                        help="address of the Dask scheduler (tcp://host:8786)")
    parser.add_argument("--manifest", required=True,
                        help="one dataset path a line, as for odocal batch")
    parser.add_argument("--jsonl", required=True, help="output file")
    parser.add_argument("--odocal", default="odocal", help="the binary on the workers")
    parser.add_argument("--chunk_size", type=int, default=1)
    parser.add_argument("batch_args", nargs="*",
                        help="more odocal batch flags, after --")
    options = parser.parse_args(argv)
    from distributed import Client  # only the command line needs a client here

    try:
        paths = read_manifest(options.manifest)
    except OSError as error:
        print(f"odocal_dask: {options.manifest}: {error.strerror}", file=sys.stderr)
        return 3
    if not paths:
        print(f"odocal_dask: {options.manifest}: lists no dataset", file=sys.stderr)
        return 3
    with Client(options.scheduler) as client:
        lines = calibrate_fleet_lines(client, paths, odocal=options.odocal,
                                      args=options.batch_args,
                                      chunk_size=options.chunk_size)
    _write_atomically(options.jsonl, lines)
    failed = sum(1 for line in lines if "error" in json.loads(line))
    print(f"odocal_dask: {len(lines)} datasets, {len(lines) - failed} ok, {failed} failed; "
          f"wrote {options.jsonl}", file=sys.stderr)
    return 4 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
