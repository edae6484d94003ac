#!/usr/bin/python3
"""Checks the include directions between the parts of odocal
(docs/architecture.md): reads every #include "..." line of include/odocal/,
src/odocal/<part>/ and apps/, and fails on one that reaches a part the
including part may not use. Standard-library and third-party includes are
not odocal's and are ignored.

Usage: check_includes.py REPO          (exit 1 and one line per violation)
       check_includes.py --self-test   (checks that violations are caught)
"""
import os
import re
import sys
import tempfile

# What each part may include besides itself, lowest part first.
ALLOWED = {
    'util': set(),
    # The ROS bag readers and message decoder: below io, above util only.
    'bag': {'util'},
    'core': {'util'},
    'io': {'bag', 'core', 'util'},
    # The simulator writes into io's dataset model (odocal/dataset.h); io
    # never includes sim, so there is no cycle.
    'sim': {'io', 'core', 'util'},
    'closed': {'io', 'sim', 'core', 'util'},
    'refine': {'io', 'sim', 'core', 'util'},
    'methods': {'closed', 'refine', 'io', 'sim', 'core', 'util'},
    'design': {'methods', 'closed', 'refine', 'io', 'sim', 'core', 'util'},
    'fleet': {'methods', 'closed', 'refine', 'io', 'sim', 'core', 'util'},
    # The bag readers and decoders (branch bag) sit below io; the ros import
    # turns their messages into io's dataset model.
    'bag': {'util'},
    'ros': {'bag', 'io', 'core', 'util'},
}
PARTS = set(ALLOWED)

# Folders below the rest of their part: a file under the folder includes of
# its own part only the folder. The refinement's passes and lanes
# (refine/passes/) are the lowest layer of refine: the terms, the residuals,
# the Ceres callback and the solves use them, never the reverse.
INNER = {
    'src/odocal/refine/passes/': 'odocal/refine/passes/',
}

# The part each public header belongs to. 'umbrella' (odocal.h) includes
# every part and is included by no part. A new public header must be added.
PUBLIC = {
    'files.h': 'util',
    'version.h': 'util',
    'types.h': 'core',
    'odometry.h': 'core',
    'dataset.h': 'io',
    'simulation.h': 'sim',
    'closed_form.h': 'closed',
    'refinement.h': 'refine',
    'refinement_options.h': 'refine',
    'validation.h': 'refine',
    'methods.h': 'methods',
    'track_design.h': 'design',
    'calibration.h': 'fleet',
    'report.h': 'fleet',
    'batch.h': 'fleet',
    'ros_import.h': 'ros',
    'input.h': 'ros',
    'odocal.h': 'umbrella',
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def target_part(include):
    """The part an include path names, 'apps', or None (not odocal's)."""
    if include.startswith('apps/'):
        return 'apps'
    m = re.match(r'odocal/([a-z_]+)/', include)
    if m:
        return ('internal:' + m.group(1)) if m.group(1) in PARTS else 'unknown'
    m = re.match(r'odocal/([a-z_0-9]+\.h)$', include)
    if m:
        return 'public:' + PUBLIC.get(m.group(1), 'unknown')
    if include.startswith('src/') or include.startswith('odocal/'):
        return 'unknown'
    return None


def check_file(path, owner, rel, problems):
    with open(path, encoding='utf-8', errors='replace') as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            include = m.group(1)
            target = target_part(include)
            if target is None:
                continue
            where = f'{rel}:{number}: "{include}"'
            if target == 'unknown':
                problems.append(f'{where}: not a known part or public header '
                                '(add it to tests/architecture/check_includes.py)')
                continue
            kind, _, part = target.partition(':')
            if owner == 'apps':
                # apps: public headers and apps/ only, like a consumer.
                if kind == 'internal':
                    problems.append(f'{where}: apps may include only public '
                                    'headers (include/odocal/) and apps/')
                continue
            if target == 'apps':
                problems.append(f'{where}: the library may not include apps/')
                continue
            if owner == 'umbrella':
                continue
            if part == 'umbrella':
                problems.append(f'{where}: no part includes the umbrella header')
                continue
            inner = next((prefix for folder, prefix in INNER.items()
                          if rel.startswith(folder)), None)
            if inner and kind == 'internal' and part == owner and \
                    not include.startswith(inner):
                problems.append(f'{where}: {inner} may include of its part '
                                'only itself')
                continue
            if part != owner and part not in ALLOWED[owner]:
                problems.append(f'{where}: part "{owner}" may not include '
                                f'part "{part}" (allowed: '
                                f'{", ".join(sorted(ALLOWED[owner])) or "none"})')


def check(repo):
    problems = []
    public_dir = os.path.join(repo, 'include', 'odocal')
    for name in sorted(os.listdir(public_dir)):
        if name not in PUBLIC:
            problems.append(f'include/odocal/{name}: public header without a '
                            'part (add it to tests/architecture/check_includes.py)')
            continue
        check_file(os.path.join(public_dir, name), PUBLIC[name],
                   f'include/odocal/{name}', problems)
    src = os.path.join(repo, 'src', 'odocal')
    for entry in sorted(os.listdir(src)):
        full = os.path.join(src, entry)
        if not os.path.isdir(full):
            if entry.endswith(('.h', '.cc')):
                problems.append(f'src/odocal/{entry}: source outside a part folder')
            continue
        if entry not in PARTS:
            problems.append(f'src/odocal/{entry}/: not a known part')
            continue
        for root, _, files in os.walk(full):
            for name in sorted(files):
                if name.endswith(('.h', '.cc')):
                    path = os.path.join(root, name)
                    check_file(path, entry, os.path.relpath(path, repo), problems)
    apps = os.path.join(repo, 'apps')
    for name in sorted(os.listdir(apps)):
        if name.endswith(('.h', '.cc')):
            check_file(os.path.join(apps, name), 'apps', f'apps/{name}', problems)
    return problems


def self_test():
    """A tree with one violation of each kind must give exactly those."""
    cases = {
        'src/odocal/io/a.cc': '#include "odocal/sim/x.h"\n',           # io -> sim
        'src/odocal/design/b.cc': '#include "odocal/calibration.h"\n',  # design -> fleet
        'src/odocal/core/c.cc': '#include "odocal/dataset.h"\n',        # core -> io
        'apps/d.cc': '#include "odocal/fleet/x.h"\n',                  # apps -> internal
        # refine/passes -> the rest of refine
        'src/odocal/refine/passes/e.cc': '#include "odocal/refine/problem.h"\n'
                                         '#include "odocal/refine/passes/x.h"\n'
                                         '#include "odocal/core/y.h"\n',
        'src/odocal/fleet/ok.cc': '#include "odocal/methods.h"\n#include <vector>\n'
                                  '#include "ceres/ceres.h"\n',
        'include/odocal/types.h': '#include "odocal/files.h"\n',
    }
    with tempfile.TemporaryDirectory() as repo:
        for rel, text in cases.items():
            path = os.path.join(repo, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, 'w') as f:
                f.write(text)
        problems = check(repo)
    expected = ['src/odocal/io/a.cc', 'src/odocal/design/b.cc',
                'src/odocal/core/c.cc', 'apps/d.cc',
                'src/odocal/refine/passes/e.cc']
    found = sorted(p.split(':')[0] for p in problems)
    if found != sorted(expected):
        print('self-test failed: expected violations in', sorted(expected),
              'got', problems)
        return 1
    print(f'self-test: {len(expected)} planted violations found, 0 false')
    return 0


def main():
    if sys.argv[1:] == ['--self-test']:
        return self_test()
    repo = sys.argv[1]
    problems = check(repo)
    for p in problems:
        print(p)
    print(f'include directions: {len(problems)} violations')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
