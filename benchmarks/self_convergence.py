#!/usr/bin/python3
"""3-D errors and effectivities against the same tank's finest 3-D run, for tanks no meridian
reference covers (domes that are not tanks of revolution, tilted gravity).

Runs `sloshfem modes --method 3d --accuracy A` as a fresh process per request and prints one row per
request: dofs, order, the largest relative eigenvalue change against the last (finest) request over
the first `--modes` modes, the largest estimate, the effectivity range (estimate / change, where
the change is above 1e-8), the estimate's order, CPU time (user + sys) and peak RSS. The finest
request's own largest estimate is printed with it: the rows mean something only where it is well
below their changes.

Usage (from the repository root, after the build):
    /usr/bin/python3 benchmarks/self_convergence.py [--bin build/bin/sloshfem] [--tank FILE] [--modes N] A... FINEST
Without --tank: the ellipsoid with semi-axes (1, 0.8, 0.6) filled to 0.9 m along the tilted gravity
(-2, 1, -9.5) (docs/performance.md, "Contact lines above a dome's equator").
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

TILTED_ELLIPSOID = """tank: {shape: ellipsoid, semi_axes: [1.0, 0.8, 0.6]}
fill: {height: 0.9}
liquid: {density: 1000.0}
gravity: [-2.0, 1.0, -9.5]
analysis: {modes: 10}
"""


def run(binary, tank, accuracy, out):
    proc = subprocess.Popen([binary, "modes", tank, "--method", "3d", "--accuracy", accuracy, "--out", out, "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        raise SystemExit(f"--accuracy {accuracy}: exit {code}: {proc.stderr.read().decode().strip()}")
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f), usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "sloshfem"))
    parser.add_argument("--tank")
    parser.add_argument("--modes", type=int, default=10)
    parser.add_argument("accuracy", nargs="+")
    args = parser.parse_args()
    if len(args.accuracy) < 2:
        raise SystemExit("need at least one request and the finest one")
    with tempfile.TemporaryDirectory() as work:
        tank = args.tank
        if tank is None:
            tank = os.path.join(work, "tilted_ellipsoid.yaml")
            with open(tank, "w") as f:
                f.write(TILTED_ELLIPSOID)
        runs = [run(args.bin, tank, a, os.path.join(work, f"out_{a}")) for a in args.accuracy]
        reference = [m["lambda"] for m in runs[-1][0]["modes"][: args.modes]]
        finest = max(m.get("relative_error_estimate", float("nan")) for m in runs[-1][0]["modes"][: args.modes])
        print(f"{tank}, {args.modes} modes; reference: --accuracy {args.accuracy[-1]}, "
              f"{runs[-1][0]['modal_solver']['dofs']} dofs, its largest estimate {finest:.2e}")
        print("| request | p | dofs | max change | max estimate | effectivity | estimate order | CPU [s] | peak [MB] |")
        print("|---|---|---|---|---|---|---|---|---|")
        for accuracy, (res, cpu, peak) in zip(args.accuracy[:-1], runs[:-1]):
            modes = res["modes"][: args.modes]
            changes = [abs(m["lambda"] / r - 1.0) for m, r in zip(modes, reference)]
            estimates = [m.get("relative_error_estimate") for m in modes]
            ratios = [e / c for e, c in zip(estimates, changes) if e is not None and c > 1e-8]
            spread = f"{min(ratios):.2f} - {max(ratios):.2f}" if ratios else "-"
            known = [e for e in estimates if e is not None]
            largest = f"{max(known):.2e}" if known else "not trusted"
            print(f"| {accuracy} | {res['input']['mesh'].get('order')} | {res['modal_solver']['dofs']} | "
                  f"{max(changes):.2e} | {largest} | {spread} | {res['error_estimate'].get('order', 0):.2f} | "
                  f"{cpu:.1f} | {peak:.0f} |")

if __name__ == "__main__":
    main()
