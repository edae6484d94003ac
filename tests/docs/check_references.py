"""The paths and identifiers the docs name exist (ctest docs.references).

Reads README.md and docs/*.md and checks every `code span` that names
  - a repository path (src/..., include/..., tests/..., apps/..., docs/...,
    scripts/..., python/..., benchmarks/..., fuzz/..., cmake/..., examples/,
    datasets/): it exists (a glob or an XXXXXX placeholder is skipped);
  - a file name alone (name.cc, .h, .py, .md, .cmake): some file of the
    repository has that name;
  - a C++ identifier in CamelCase (RefineCalibration, DefaultRosMethod()) or
    a constant (kSkidSteerMaxWheelbaseRatio): the word occurs in the sources
    (include/, src/, apps/, python/, tests/, benchmarks/, fuzz/, scripts/);
  - a test, Suite.Name (ScreenGrid.LeavesOutThePointsNearAKnownMinimum):
    the name occurs in tests/.
and that docs/architecture.md's table of parts is the tree: one row per
folder of src/odocal/, each row's folder exists, and every public header of
include/odocal/ (but the umbrella odocal.h) is in exactly one row.

docs/performance.md is a log of measurements of the code as it was when
measured: its identifiers are not checked (its paths are). A few names are
not the repository's (files CMake generates, a consumer's own files) and are
listed in NOT_IN_THE_REPOSITORY with the reason.

Usage: check_references.py SOURCE_DIR
       check_references.py --self-test   (planted faults are all caught)
"""

import os
import pathlib
import re
import sys
import tempfile

CODE = re.compile(r"`([^`\n]+)`")
PATH = re.compile(r"^(?:src|include|tests|apps|scripts|docs|python|benchmarks|fuzz|"
                  r"cmake|examples|datasets)/[\w./{},-]*$")
FILE = re.compile(r"^[\w-]+\.(?:cc|h|py|pyi|md|cmake)$")
IDENTIFIER = re.compile(r"^((?:[A-Z][a-z0-9]+(?:[A-Z][a-z0-9]*)+)|k[A-Z][A-Za-z0-9]+)(?:\(\))?$")
TEST_NAME = re.compile(r"^([A-Z]\w+)\.([A-Z]\w+)$")
SOURCE_DIRS = ("include", "src", "apps", "python", "tests", "benchmarks", "fuzz", "scripts")
SOURCE_SUFFIXES = {".h", ".cc", ".py", ".pyi", ".cmake", ".txt", ".sh", ""}
HISTORICAL = {"performance.md"}

NOT_IN_THE_REPOSITORY = {
    # Written by `cmake --install` (docs/fleet.md, "find_package").
    "odocalConfig.cmake", "odocalConfigVersion.cmake", "odocalTargets.cmake",
    "SameMajorVersion",
    # A consumer's own source file in the fleet.md walk-through.
    "main.cc",
}


def files_of(root):
    """Every file of the tree but build trees, npm's and git's."""
    skip = {"node_modules", ".git"}
    for top, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in skip and not d.startswith("build")]
        for name in files:
            yield pathlib.Path(top) / name


def expand_braces(path):
    """'a/{b,c}.h' -> ['a/b.h', 'a/c.h'] (one brace group)."""
    m = re.search(r"\{([^{}]*)\}", path)
    if not m:
        return [path]
    return [path[:m.start()] + alt + path[m.end():] for alt in m.group(1).split(",")]


def check_architecture_table(root, problems):
    text = (root / "docs" / "architecture.md").read_text(encoding="utf-8")
    section = text.split("## The parts, lowest first", 1)[-1].split("\n## ", 1)[0]
    folders, headers = set(), {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 4 or not cells[1].startswith("`"):
            continue
        folder = cells[1].strip("`").rstrip("/")
        folders.add(folder)
        if not (root / folder).is_dir():
            problems.append(f"docs/architecture.md: part {cells[0]}: no folder {folder}")
        for header in CODE.findall(cells[2]):
            headers.setdefault(header, []).append(cells[0])
    for part in sorted((root / "src" / "odocal").iterdir()):
        if part.is_dir() and f"src/odocal/{part.name}" not in folders:
            problems.append(f"docs/architecture.md: src/odocal/{part.name} has no row")
    for header in sorted((root / "include" / "odocal").glob("*.h")):
        rows = headers.get(header.name, [])
        if header.name != "odocal.h" and len(rows) != 1:
            problems.append(f"docs/architecture.md: include/odocal/{header.name} is in "
                            f"{len(rows)} rows of the table, not 1")
    for header in headers:
        if not (root / "include" / "odocal" / header).exists():
            problems.append(f"docs/architecture.md: the table names {header}, which is not "
                            "in include/odocal/")


def check(root):
    names, sources, tests = set(), [], []
    for path in files_of(root):
        names.add(path.name)
        rel = path.relative_to(root)
        if rel.parts[0] in SOURCE_DIRS and path.suffix in SOURCE_SUFFIXES:
            text = path.read_text(encoding="utf-8", errors="replace")
            sources.append(text)
            if rel.parts[0] == "tests":
                tests.append(text)
    words = set(re.findall(r"\b\w+\b", "\n".join(sources)))
    test_words = set(re.findall(r"\b\w+\b", "\n".join(tests)))
    problems = []
    docs = sorted((root / "docs").glob("*.md")) + [root / "README.md"]
    for doc in docs:
        for number, line in enumerate(doc.read_text(encoding="utf-8").splitlines(), 1):
            where = f"{doc.relative_to(root)}:{number}"
            for span in CODE.findall(line):
                span = span.strip()
                if span in NOT_IN_THE_REPOSITORY:
                    continue
                if PATH.match(span):
                    if "*" in span or "XXXXXX" in span:
                        continue
                    for path in expand_braces(span.rstrip("/")):
                        if not (root / path).exists():
                            problems.append(f"{where}: no such path: {path}")
                elif FILE.match(span):
                    if span not in names:
                        problems.append(f"{where}: no file named {span}")
                elif doc.name in HISTORICAL:
                    continue
                elif IDENTIFIER.match(span):
                    if IDENTIFIER.match(span).group(1) not in words:
                        problems.append(f"{where}: {span} is not in the sources")
                elif TEST_NAME.match(span):
                    suite, name = TEST_NAME.match(span).groups()
                    if suite not in test_words or name not in test_words:
                        problems.append(f"{where}: no test {span} in tests/")
    check_architecture_table(root, problems)
    return problems


def self_test():
    """Plants one fault of each kind in a small tree; each must be caught."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for folder in ("docs", "include/odocal", "src/odocal/core", "src/odocal/gone",
                       "tests"):
            (root / folder).mkdir(parents=True)
        (root / "include/odocal/types.h").write_text("struct Pose2 {};\n")
        (root / "include/odocal/orphan.h").write_text("\n")
        (root / "src/odocal/core/odometry.cc").write_text("void IntegrateOdometry();\n")
        (root / "tests/odometry_test.cc").write_text("TEST(Odometry, Integrates) {}\n")
        (root / "README.md").write_text(
            "`src/odocal/core/odometry.cc` `IntegrateOdometry` `Odometry.Integrates`\n")
        (root / "docs/architecture.md").write_text(
            "## The parts, lowest first\n\n| part | folder | public headers | holds |\n"
            "| --- | --- | --- | --- |\n| core | `src/odocal/core/` | `types.h`, `lanes.h` | x |\n"
            "| lost | `src/odocal/lost/` | (none) | x |\n")
        (root / "docs/a.md").write_text(
            "`src/odocal/core/removed.cc` `removed_test.py` `RemovedFunction()` "
            "`kRemovedConstant` `Odometry.Removed`\n")
        (root / "docs/performance.md").write_text("`OldFunction` `src/odocal/old.cc`\n")
        problems = check(root)
        expected = ["no such path: src/odocal/core/removed.cc", "no file named removed_test.py",
                    "RemovedFunction() is not in", "kRemovedConstant is not in",
                    "no test Odometry.Removed", "no such path: src/odocal/old.cc",
                    "part lost: no folder", "src/odocal/gone has no row",
                    "orphan.h is in 0 rows", "names lanes.h",
                    # The table's own spans are checked as any other.
                    "no file named lanes.h", "no such path: src/odocal/lost"]
        missed = [e for e in expected if not any(e in p for p in problems)]
        unexpected = [p for p in problems if not any(e in p for e in expected)]
        if missed or unexpected or any("OldFunction" in p for p in problems):
            print("self-test: missed", missed, "unexpected", unexpected, file=sys.stderr)
            return 1
        print(f"self-test: all {len(expected)} planted faults caught")
        return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(pathlib.Path(argv[1]))
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        print(f"check_references: {len(problems)} names in the docs that the tree does not "
              "have", file=sys.stderr)
        return 1
    print("check_references: every path and identifier the docs name exists")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
