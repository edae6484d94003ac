#!/usr/bin/python3
"""The file-size and function-length census of odocal's sources
(docs/architecture.md): lines per file and per function body in src/,
include/ and apps/. Prints the largest ones; with --max_file_lines N and
--max_function_lines M exits 1 when one is larger.

A function is a brace block opened at the end of a line that looks like a
definition (a ')' before the '{', optionally 'const', 'override' or an
initialiser list) and closed by the matching brace; lambdas inside a
function count towards it. Comments and string literals are blanked before
the braces are counted.
"""
import argparse
import os
import re
import sys

DEF_END = re.compile(r'\)\s*(const)?\s*(override|final|noexcept)?\s*(->\s*[\w:<>, ]+)?\s*\{\s*$')
CONTROL = re.compile(r'^\s*(if|for|while|switch|catch|else|do)\b|\}\s*else|^\s*\[|=\s*\[|return\s+\[')


def strip(text):
    text = re.sub(r'//[^\n]*', '', text)
    text = re.sub(r'/\*.*?\*/', lambda m: '\n' * m.group(0).count('\n'), text, flags=re.S)
    text = re.sub(r'R"\((.*?)\)"', lambda m: '""' + '\n' * m.group(0).count('\n'), text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    text = re.sub(r"'(\\.|[^'\\\n])'", "''", text)
    return text


def functions(path):
    lines = strip(open(path, encoding='utf-8', errors='replace').read()).split('\n')
    found = []
    i = 0
    while i < len(lines):
        line = lines[i]
        start = i
        if DEF_END.search(line):
            # The signature may start on earlier lines; find its first line.
            while start > 0 and lines[start - 1].strip() and \
                    not lines[start - 1].rstrip().endswith((';', '}', '{', ':')) \
                    and not lines[start - 1].lstrip().startswith('#'):
                start -= 1
        first = lines[start]
        if DEF_END.search(line) and not CONTROL.search(first) and \
                len(first) - len(first.lstrip()) <= 2:
            depth = 0
            j = i
            while j < len(lines):
                depth += lines[j].count('{') - lines[j].count('}')
                if depth <= 0:
                    break
                j += 1
            name = re.search(r'([\w:~<>]+)\s*\(', ' '.join(l.strip() for l in lines[start:i + 1]))
            found.append((j - start + 1, name.group(1) if name else '?', start + 1))
            i = j + 1
            continue
        i += 1
    return found


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('repo')
    parser.add_argument('--max_file_lines', type=int, default=0)
    parser.add_argument('--max_function_lines', type=int, default=0)
    parser.add_argument('--top', type=int, default=5)
    args = parser.parse_args()
    files, funcs = [], []
    for top in ('src', 'include', 'apps'):
        for root, _, names in os.walk(os.path.join(args.repo, top)):
            for name in names:
                if name.endswith(('.h', '.cc')):
                    path = os.path.join(root, name)
                    rel = os.path.relpath(path, args.repo)
                    files.append((sum(1 for _ in open(path, encoding='utf-8', errors='replace')), rel))
                    for length, fname, line in functions(path):
                        funcs.append((length, f'{rel}:{line} {fname}'))
    files.sort(reverse=True)
    funcs.sort(reverse=True)
    print(f'{len(files)} files, {len(funcs)} functions')
    print('largest files:')
    for n, rel in files[:args.top]:
        print(f'  {n:5d} {rel}')
    print('longest functions (lines, signature to closing brace):')
    for n, where in funcs[:args.top]:
        print(f'  {n:5d} {where}')
    bad = [f for f in files if args.max_file_lines and f[0] > args.max_file_lines]
    bad += [f for f in funcs if args.max_function_lines and f[0] > args.max_function_lines]
    for n, where in bad:
        print(f'over the limit: {n} lines: {where}')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
