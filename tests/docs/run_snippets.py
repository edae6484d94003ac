"""Runs the marked examples of README.md and docs/*.md against a build (ctest docs.snippets).

A marked example is a fenced block whose opening fence (```sh or ```python)
follows a line `<!-- snippet -->` (blank lines between allowed). The examples
of one document run in order in one scratch directory that holds links to the
repository's datasets/, tests/, examples/, scripts/ and python/ and to the build
directory as build/, as a reader would run them from the repository root:
sh blocks with `bash -euo pipefail`, python blocks in this process, one
namespace per document (as cells of one notebook), with `build/python` on
sys.path and matplotlib's non-interactive backend. The build directory is
first on PATH (`odocal`), then one where `python3` is /usr/bin/python3. Any failing example fails the test, naming the file
and line; so does a marker without a fenced sh or python block after it.

Usage: run_snippets.py SOURCE_DIR BUILD_DIR
"""

import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time
import traceback

MARKER = "<!-- snippet -->"
FENCE = re.compile(r"^```(sh|python)\s*$")
LINKED = ("datasets", "tests", "examples", "scripts", "python")
SNIPPET_TIMEOUT_S = 600  # the slowest (a Dask LocalCluster) takes ~20 s alone


def extract(path):
    """[(line, language, text)] of the marked blocks of one Markdown file."""
    lines = path.read_text(encoding="utf-8").splitlines()
    snippets = []
    i = 0
    while i < len(lines):
        if lines[i].strip() != MARKER:
            i += 1
            continue
        marker_line = i + 1
        i += 1
        while i < len(lines) and not lines[i].strip():
            i += 1
        match = FENCE.match(lines[i]) if i < len(lines) else None
        if match is None:
            raise SystemExit(f"{path}:{marker_line}: {MARKER} not followed by a ```sh or "
                             "```python block")
        start = i + 1
        i = start
        while i < len(lines) and lines[i].rstrip() != "```":
            i += 1
        if i == len(lines):
            raise SystemExit(f"{path}:{start}: unterminated ``` block")
        snippets.append((start, match.group(1), "\n".join(lines[start:i]) + "\n"))
        i += 1
    return snippets


def scratch_dir(parent, source, build):
    """A directory laid out like the repository root, build/ the build."""
    work = pathlib.Path(tempfile.mkdtemp(dir=parent))
    for name in LINKED:
        (work / name).symlink_to(source / name)
    (work / "build").symlink_to(build)
    return work


def run_document(doc, snippets, source, build, parent):
    """Runs one document's examples; returns the failures as strings."""
    work = scratch_dir(parent, source, build)
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(build), str(parent / "bin"), env.get("PATH", "")])
    env["PYTHONPATH"] = str(build / "python")
    env["MPLBACKEND"] = "Agg"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    namespace = {"__name__": f"snippets:{doc}"}
    failures = []
    cwd = os.getcwd()
    for line, language, text in snippets:
        where = f"{doc}:{line}"
        started = time.monotonic()
        if language == "sh":
            status = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=work,
                                    env=env, timeout=SNIPPET_TIMEOUT_S).returncode
            ok = status == 0
            if not ok:
                failures.append(f"{where}: sh example exited {status}")
        else:
            os.chdir(work)
            try:
                exec(compile(text, where, "exec"), namespace)
                ok = True
            except BaseException:  # pylint: disable=broad-except
                ok = False
                failures.append(f"{where}: python example raised\n{traceback.format_exc()}")
            finally:
                os.chdir(cwd)
        print(f"{'ok  ' if ok else 'FAIL'} {where} ({language}, "
              f"{time.monotonic() - started:.1f} s)", flush=True)
    return failures


def main(argv):
    if len(argv) != 3:
        raise SystemExit(__doc__)
    source = pathlib.Path(argv[1]).resolve()
    build = pathlib.Path(argv[2]).resolve()
    sys.path.insert(0, str(build / "python"))
    os.environ["MPLBACKEND"] = "Agg"
    docs = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    counts = {}
    failures = []
    with tempfile.TemporaryDirectory(prefix="odocal-snippets-") as parent:
        parent = pathlib.Path(parent)
        # `python3` in an example is Debian's, as on the machine the docs describe.
        (parent / "bin").mkdir()
        (parent / "bin" / "python3").symlink_to("/usr/bin/python3")
        marked = [(str(path.relative_to(source)), extract(path)) for path in docs]
        for doc, snippets in marked:
            if not snippets:
                continue
            counts[doc] = len(snippets)
            failures += run_document(doc, snippets, source, build, parent)
    total = sum(counts.values())
    print(f"ran {total} snippets: " + ", ".join(f"{d} {n}" for d, n in counts.items()))
    if "README.md" not in counts:
        failures.append("README.md: no marked example")
    for failure in failures:
        print(failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
