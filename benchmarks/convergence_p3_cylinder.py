#!/usr/bin/python3
"""Curved P3 on the upright cylinder R = h = 1 (10 modes, `modes --method 3d`): for each request,
the mesh, the worst true error over all modes against (k/R) tanh(k h/R) (k the zeros of J_m'),
the worst estimate, the effectivity range (estimate / true error per mode), the model coefficient
worst error / (k_N h_s)^6 that fem/mesh_error_model.hpp's P3 constant is fitted from, the stage
timings of results.json, wall and CPU time (user + sys, wait4) and peak memory.

Usage: /usr/bin/python3 benchmarks/convergence_p3_cylinder.py [--bin build/bin/sloshfem]
       [--accuracy 1e-4 1e-5 1e-6] [--order 3] [--extra ARG ...]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from performance import CYLINDER_10_MODES, cylinder_reference  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TANK = CYLINDER_10_MODES


def per_mode_errors(modes, reference):
    """(true error, estimate) of every mode; modes within 1e-3 of each other share a reference."""
    rows, distinct, last = [], -1, None
    for m in modes:
        if last is None or abs(m["lambda"] - last) > 1e-3 * m["lambda"]:
            distinct += 1
        last = m["lambda"]
        ref = reference[distinct]
        rows.append((abs(m["lambda"] - ref) / ref, m.get("relative_error_estimate")))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "sloshfem"))
    parser.add_argument("--accuracy", nargs="*", default=["1e-4", "1e-5", "1e-6"])
    parser.add_argument("--order", default="3")
    parser.add_argument("--extra", nargs="*", default=[])
    args = parser.parse_args()
    reference = cylinder_reference(1.0, 1.0, 12)
    print(f"load average before the runs: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("| order | request | h_s | dofs | worst true | worst estimate | effectivity | C = true/(k_N h_s)^6 | "
          "stages s (mesh, assembly, modes, estimate) | wall s | CPU s | peak MB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        tank = os.path.join(work, "cylinder.yaml")
        with open(tank, "w") as f:
            f.write(TANK)
        for accuracy in args.accuracy:
            out = os.path.join(work, "out_" + accuracy)
            command = [args.bin, "modes", tank, "--method", "3d", "--order", args.order, "--accuracy", accuracy,
                       "--out", out, "--quiet", *args.extra]
            start = time.monotonic()
            proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            _, status, usage = os.wait4(proc.pid, 0)
            wall = time.monotonic() - start
            err = proc.stderr.read().decode()
            if os.waitstatus_to_exitcode(status) != 0:
                print(f"| {args.order} | {accuracy} | exit {os.waitstatus_to_exitcode(status)}: {err.strip()} |")
                continue
            with open(os.path.join(out, "results.json")) as f:
                results = json.load(f)
            rows = per_mode_errors(results["modes"], reference)
            true = max(r[0] for r in rows)
            estimates = [r[1] for r in rows if isinstance(r[1], (int, float))]
            effectivity = [r[1] / r[0] for r in rows if isinstance(r[1], (int, float)) and r[0] > 1e-10]
            h_s = results["mesh"].get("surface_size", float("nan"))
            # Weyl (fem/mesh_sizing.hpp): the positive root of A k^2 + P k = 4 pi (N + 1), A = pi, P = 2 pi.
            k_n = (-2.0 + math.sqrt(4.0 + 16.0 * 11)) / 2.0
            timings = results.get("timings", {})
            stages = ", ".join(f"{k} {v:.2f}" for k, v in timings.items() if isinstance(v, (int, float)))
            eff = f"{min(effectivity):.2f} to {max(effectivity):.2f}" if effectivity else "not trusted"
            est = f"{max(estimates):.3g}" if estimates else "-"
            print(f"| {results['mesh']['order']} | {accuracy} | {h_s:.4g} | {results['mesh']['dofs']} | {true:.3g} | "
                  f"{est} | {eff} | {true / (k_n * h_s) ** 6:.3g} | {stages} | {wall:.1f} | "
                  f"{usage.ru_utime + usage.ru_stime:.1f} | {usage.ru_maxrss / 1024:.0f} |")


if __name__ == "__main__":
    main()
