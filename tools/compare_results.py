#!/usr/bin/env python3
"""Compares two trees of sloshfem output directories (e.g. a baseline and a rerun of `analyze` on
every bundled tank), timings aside.

  tools/compare_results.py BASE NEW [--tolerance REL]

Every results.json (any *.json) under BASE is compared with the file at the same relative path
under NEW, value by value, skipping what depends on the machine or the clock rather than on the
computation: `timings` blocks, keys ending in `seconds`, thread counts (`threads`,
`*_blas_threads`) and the BLAS library path. Numbers must be equal (or within REL relative
difference with --tolerance); every other file except the HTML pages (which print timings) must be
byte-identical, the lines of sloshfem_model.m that carry timings aside. Prints one line per directory and a summary; exits 1 when anything differs or a
file is missing on either side."""
import argparse
import json
import math
import pathlib
import sys

SKIPPED_KEYS = {"timings", "threads", "library"}


def skipped(key: str) -> bool:
    return key in SKIPPED_KEYS or key.endswith("seconds") or key.endswith("_blas_threads")


def clock_free(path: pathlib.Path) -> bytes:
    """The file's bytes; for the MATLAB script, without its lines that carry timings."""
    data = path.read_bytes()
    if path.suffix != ".m":
        return data
    return b"\n".join(line for line in data.split(b"\n") if b"seconds" not in line and b"timings" not in line)


def compare(a, b, path, tolerance, out):
    """Appends to `out` a description of every difference between JSON values a and b."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if skipped(key):
                continue
            if key not in a or key not in b:
                out.append(f"{path}/{key}: only in {'new' if key not in a else 'base'}")
                continue
            compare(a[key], b[key], f"{path}/{key}", tolerance, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} entries, now {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}[{i}]", tolerance, out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)):
            return
        scale = max(abs(a), abs(b))
        if tolerance > 0 and abs(a - b) <= tolerance * scale:
            return
        out.append(f"{path}: {a!r} -> {b!r} (relative {abs(a - b) / scale:.3g})")
    elif a != b:
        out.append(f"{path}: {json.dumps(a)[:80]} -> {json.dumps(b)[:80]}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("base", type=pathlib.Path)
    parser.add_argument("new", type=pathlib.Path)
    parser.add_argument("--tolerance", type=float, default=0.0, help="relative tolerance on numbers (default 0: equal)")
    args = parser.parse_args()
    base_files = {p.relative_to(args.base) for p in args.base.rglob("*") if p.is_file()}
    new_files = {p.relative_to(args.new) for p in args.new.rglob("*") if p.is_file()}
    directories = sorted({p.parts[0] if len(p.parts) > 1 else "." for p in base_files | new_files})
    total_bad = 0
    for directory in directories:
        mine = sorted(p for p in base_files | new_files if (p.parts[0] if len(p.parts) > 1 else ".") == directory)
        problems, compared = [], 0
        for rel in mine:
            if rel not in new_files or rel not in base_files:
                problems.append(f"{rel}: only in {'base' if rel not in new_files else 'new'}")
                continue
            if rel.suffix == ".html":
                continue
            compared += 1
            a, b = args.base / rel, args.new / rel
            if rel.suffix == ".json":
                differences = []
                compare(json.loads(a.read_text()), json.loads(b.read_text()), str(rel), args.tolerance, differences)
                problems += differences
            elif clock_free(a) != clock_free(b):
                problems.append(f"{rel}: bytes differ")
        total_bad += bool(problems)
        print(f"{directory}: {'identical' if not problems else str(len(problems)) + ' differences'} "
              f"({compared} files compared, timings aside)")
        for line in problems[:20]:
            print("  " + line)
        if len(problems) > 20:
            print(f"  ... {len(problems) - 20} more")
    print(f"{len(directories) - total_bad} of {len(directories)} directories unchanged")
    return 1 if total_bad else 0


if __name__ == "__main__":
    sys.exit(main())
