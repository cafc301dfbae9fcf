#!/usr/bin/python3
"""A/B timing of two sloshfem binaries on the P3 cylinder of issue 27 (R = h = 1, 10 modes,
`modes --method 3d --order 3`), the runs alternating A, B, A, B... so that a shared machine's load
falls on both alike. Per run: wall, CPU (user + sys, wait4), sys alone, peak memory, minor page
faults (ru_minflt, which also counts the pages a MAP_POPULATE maps; `perf stat -e page-faults`
counts the trapped ones only) and the stages of results.json (mesh, assembly, factorisation, eigensolve); then the median
of each column per binary and request, and the largest relative difference between the two
binaries' results.json numbers (timings, machine resources and the software block left out),
relative to the largest magnitude of the same field.

Usage: /usr/bin/python3 benchmarks/ab_cylinder.py --bins A_BINARY B_BINARY [--accuracy 1e-5 1e-6]
       [--repeat 3] [--extra ARG ...]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from performance import CYLINDER_10_MODES  # noqa: E402

SKIPPED = ("timings", "software", "seconds")


def numbers(node, path=""):
    """Flattened numeric leaves of results.json, without timings and machine details."""
    if isinstance(node, dict):
        for key, value in node.items():
            if not any(s in key for s in SKIPPED):
                yield from numbers(value, f"{path}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from numbers(value, f"{path}[{i}]")
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, float(node)


def largest_difference(a, b):
    """(relative difference, path) of the numeric fields of two results.json."""
    fa, fb = dict(numbers(a)), dict(numbers(b))
    if set(fa) != set(fb):
        return float("inf"), "fields differ: " + ", ".join(sorted(set(fa) ^ set(fb))[:4])
    scale = {}
    for path, value in fa.items():
        field = path.split("[")[0] + "/" + path.rsplit("/", 1)[-1]
        scale[field] = max(scale.get(field, 0.0), abs(value), abs(fb[path]))
    worst, where = 0.0, ""
    for path, value in fa.items():
        field = path.split("[")[0] + "/" + path.rsplit("/", 1)[-1]
        d = abs(value - fb[path]) / scale[field] if scale[field] > 0 else 0.0
        if d > worst:
            worst, where = d, path
    return worst, where


def run(binary, tank, accuracy, out, extra):
    command = [binary, "modes", tank, "--method", "3d", "--order", "3", "--accuracy", accuracy, "--out", out,
               "--quiet", *extra]
    start = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{binary} exited with {os.waitstatus_to_exitcode(status)}: {proc.stderr.read().decode()}")
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    t, m = results.get("timings", {}), results.get("modal_solver", {})
    row = {"wall": wall, "cpu": usage.ru_utime + usage.ru_stime, "sys": usage.ru_stime,
           "peak MB": usage.ru_maxrss / 1024, "faults k": usage.ru_minflt / 1000, "mesh": t.get("mesh", 0),
           "assembly": t.get("assembly", 0), "factor": m.get("factor_seconds", 0), "eigen": m.get("eigen_seconds", 0)}
    return row, results


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bins", nargs=2, required=True)
    parser.add_argument("--accuracy", nargs="*", default=["1e-5", "1e-6"])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--extra", nargs="*", default=[])
    args = parser.parse_args()
    columns = ["wall", "cpu", "sys", "peak MB", "faults k", "mesh", "assembly", "factor", "eigen"]
    print(f"load average before the runs: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("| binary | request | run | " + " | ".join(columns) + " |")
    print("|---" * (len(columns) + 3) + "|")
    rows = {}
    with tempfile.TemporaryDirectory() as work:
        tank = os.path.join(work, "cylinder.yaml")
        with open(tank, "w") as f:
            f.write(CYLINDER_10_MODES)
        for accuracy in args.accuracy:
            last = {}
            for r in range(args.repeat):
                for label, binary in zip("AB", args.bins):
                    row, results = run(binary, tank, accuracy, os.path.join(work, f"{label}_{accuracy}"), args.extra)
                    rows.setdefault((label, accuracy), []).append(row)
                    last[label] = results
                    print(f"| {label} | {accuracy} | {r + 1} | " + " | ".join(f"{row[c]:.3g}" for c in columns) + " |")
                    sys.stdout.flush()
            diff, where = largest_difference(last["A"], last["B"])
            print(f"|   | {accuracy} | results.json: largest relative difference {diff:.3g} ({where}) |")
    print("\nmedians")
    print("| binary | request | " + " | ".join(columns) + " |")
    print("|---" * (len(columns) + 2) + "|")
    for (label, accuracy), rs in rows.items():
        print(f"| {label} | {accuracy} | " + " | ".join(f"{statistics.median(r[c] for r in rs):.3g}" for c in columns)
              + " |")
    print(f"A = {args.bins[0]}, B = {args.bins[1]}")


if __name__ == "__main__":
    main()
