#!/usr/bin/python3
"""Cost of an answer at default settings, and accuracy versus time.

Runs `sloshfem analyze` (or `modes`) as a fresh process per case and prints Markdown tables:
  1. one row per case (every data/tanks example plus a few tanks no example covers) with the
     stage times, wall time, peak resident memory (wait4's ru_maxrss), dofs, n_G, the worst
     error estimate and, where a closed form exists, the worst true error over the first six
     distinct modes;
  2. for the upright cylinder and the box, accuracy versus time (true errors) at the default
     accuracy and three others.

Usage (from the repository root, after the build):
    /usr/bin/python3 benchmarks/performance.py [--bin build/bin/sloshfem] [--only NAME ...] [--skip-accuracy]
Absolute times move by about 30 % between runs on shared machines; compare within one run. The CPU
column (user + sys of the process, wait4) moves less than the wall time when other jobs share the cores.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

from scipy.special import jnp_zeros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The upright cylinder R = h = 1 with 10 modes, the tank of the accuracy tables and of the
# FEniCSx comparison.
CYLINDER_10_MODES = """tank: {shape: cylinder, radius: 1.0, length: 2.0}
fill: {height: 1.0}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
analysis: {modes: 10}
"""

EXTRA_TANKS = {
    "sphere_half_12": """tank: {shape: sphere, radius: 1.0}
fill: {height: 1.0}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
analysis: {modes: 12}
""",
    "sphere_0.875": """tank: {shape: sphere, radius: 1.0}
fill: {fraction: 0.875}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
analysis: {modes: 10}
""",
    "horizontal_cylinder_half_16": """tank: {shape: cylinder, radius: 1.0, length: 3.0, axis: [1, 0, 0]}
fill: {fraction: 0.5}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
analysis: {modes: 16}
""",
    "tilted_capsule": """tank:
  shape: capsule
  radius: 1.0
  length: 2.0
  domes: {bottom: hemispherical, top: {ellipsoidal: 0.7}}
  axis: [0.2588190451, 0, 0.9659258263]
fill: {fraction: 0.6}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
analysis: {modes: 10}
""",
}


def cylinder_reference(radius, depth, count):
    """Sorted distinct lambda = (k/R) tanh(k h/R) of an upright cylinder, k zeros of J_m'."""
    values = []
    for m in range(0, 12):
        zeros = jnp_zeros(m, 6)
        for k in zeros:
            if k > 0:
                values.append(k / radius * math.tanh(k * depth / radius))
    return sorted(values)[:count]


def box_reference(a, b, depth, count):
    values = set()
    for i in range(0, 12):
        for j in range(0, 12):
            if i == 0 and j == 0:
                continue
            k = math.pi * math.hypot(i / a, j / b)
            values.add(round(k * math.tanh(k * depth), 12))
    return sorted(values)[:count]


def distinct_errors(modes, reference, count=6):
    """Worst relative error and estimate over the first `count` distinct modes (their mean lambda)."""
    # Modes within 1e-3 of each other are one distinct mode: split cos/sin pairs, and the exactly
    # degenerate modes of a box, which a mesh splits into separate groups.
    groups = []
    for m in modes:
        last = groups[-1]["members"][-1]["lambda"] if groups else None
        if last is not None and abs(m["lambda"] - last) <= 1e-3 * m["lambda"]:
            groups[-1]["members"].append(m)
        else:
            groups.append({"members": [m]})
    worst_true, worst_estimate, ratios, trusted_groups = 0.0, 0.0, [], 0
    for g, ref in zip(groups[:count], reference[:count]):
        lam = sum(m["lambda"] for m in g["members"]) / len(g["members"])
        true = abs(lam - ref) / ref
        worst_true = max(worst_true, true)
        # A mode whose estimate is not trusted has none in results.json: "-" when no mode has one.
        estimates = [m["relative_error_estimate"] for m in g["members"] if "relative_error_estimate" in m]
        if not estimates:
            continue
        est = max(estimates)
        worst_estimate = max(worst_estimate, est)
        trusted_groups += 1
        if true > 1e-8:
            ratios.append(est / true)
    return worst_true, (worst_estimate if trusted_groups else float("nan")), ratios


def run(binary, command, tank, out, extra=()):
    start = time.monotonic()
    proc = subprocess.Popen([binary, command, tank, "--out", out, "--quiet", *extra],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    stderr = proc.stderr.read().decode()
    code = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    if code != 0:
        return {"error": f"exit {code}: {stderr.strip()}", "wall": wall, "cpu": cpu, "peak_mb": usage.ru_maxrss / 1024}
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    return {"results": results, "wall": wall, "cpu": cpu, "peak_mb": usage.ru_maxrss / 1024}


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}g}"


def default_table(binary, work, only):
    cases = []
    for name in sorted(os.listdir(os.path.join(ROOT, "data", "tanks"))):
        if name.endswith(".yaml"):
            cases.append((name[:-5], os.path.join(ROOT, "data", "tanks", name)))
    for name, text in EXTRA_TANKS.items():
        path = os.path.join(work, name + ".yaml")
        with open(path, "w") as f:
            f.write(text)
        cases.append((name, path))
    references = {"cylinder": cylinder_reference(1.0, 1.0, 6), "box": box_reference(2.0, 1.0, 0.5, 6)}
    print("| case | method | wall s | CPU s | peak MB | mesh s | modes s | estimate s | coupling s | dofs | n_G | "
          "worst estimate (6 distinct) | worst true error (6 distinct) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, path in cases:
        if only and name not in only:
            continue
        r = run(binary, "analyze", path, os.path.join(work, "out_" + name))
        if "error" in r:
            print(f"| {name} | - | {fmt(r['wall'])} | {fmt(r['cpu'])} | {r['peak_mb']:.0f} | {r['error']} |||||||||")
            continue
        res = r["results"]
        t = res.get("timings", {})
        coupling = t.get("stokes_zhukovsky", 0.0) + t.get("reduced_model", 0.0)
        modes = res.get("modes", [])
        reference = references.get(name)
        worst_true = "-"
        if reference:
            worst_true, worst_est, _ = distinct_errors(modes, reference)
        else:
            _, worst_est, _ = distinct_errors(modes, [1.0] * 6)
        # modal_solver counts the unknowns of the computation (the meridian section's on that path,
        # where `mesh` describes the revolved picture).
        solver = res["modal_solver"]
        print(f"| {name} | {res.get('method', '3d')} | {fmt(r['wall'])} | {fmt(r['cpu'])} | {r['peak_mb']:.0f} | "
              f"{fmt(t.get('mesh'))} | {fmt(t.get('modes'))} | "
              f"{fmt(t.get('error_estimate'))} | {fmt(coupling)} | {solver['dofs']} | "
              f"{solver['free_surface_dofs']} | {fmt(worst_est, 2)} | "
              f"{worst_true if worst_true == '-' else fmt(worst_true, 2)} |")
        sys.stdout.flush()


def accuracy_table(binary, work, only):
    cylinder = os.path.join(ROOT, "data", "tanks", "cylinder.yaml")
    # The cylinder twice: the 3-D engine, and what `auto` picks for it (the meridian path).
    tanks = {
        "cylinder": (cylinder, cylinder_reference(1.0, 1.0, 6), ["--method", "3d"]),
        "cylinder (auto)": (cylinder, cylinder_reference(1.0, 1.0, 6), []),
        "box": (os.path.join(ROOT, "data", "tanks", "box.yaml"), box_reference(2.0, 1.0, 0.5, 6), []),
    }
    print()
    print("| tank | method | --accuracy | wall s | CPU s | peak MB | dofs | n_G | worst true error (6 distinct) | "
          "worst estimate | estimate / true error (range) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, (path, reference, extra) in tanks.items():
        if only and name.split()[0] not in only:
            continue
        for accuracy in ["3e-4", "1e-4", "3e-5", "1e-5"]:
            out = os.path.join(work, f"acc_{name.replace(' ', '_')}_{accuracy}")
            r = run(binary, "modes", path, out, ["--accuracy", accuracy, *extra])
            if "error" in r:
                print(f"| {name} | - | {accuracy} | {fmt(r['wall'])} | {fmt(r['cpu'])} | {r['peak_mb']:.0f} | "
                      f"{r['error']} |||||")
                continue
            res = r["results"]
            solver = res["modal_solver"]
            worst_true, worst_est, ratios = distinct_errors(res["modes"], reference)
            spread = f"{min(ratios):.2f} - {max(ratios):.2f}" if ratios else "-"
            print(f"| {name} | {res.get('method', '3d')} | {accuracy} | {fmt(r['wall'])} | {fmt(r['cpu'])} | "
                  f"{r['peak_mb']:.0f} | {solver['dofs']} | {solver['free_surface_dofs']} | {fmt(worst_true, 2)} | "
                  f"{fmt(worst_est, 2)} | {spread} |")
            sys.stdout.flush()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "sloshfem"))
    parser.add_argument("--only", nargs="*", default=[])
    parser.add_argument("--skip-accuracy", action="store_true")
    args = parser.parse_args()
    version = subprocess.run([args.bin, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"machine: {os.cpu_count()} cores, {os.uname().machine}; {version.replace(chr(10), '; ')}; "
          f"load average at start {os.getloadavg()[0]:.1f}")
    print()
    with tempfile.TemporaryDirectory() as work:
        default_table(args.bin, work, args.only)
        if not args.skip_accuracy:
            accuracy_table(args.bin, work, args.only)


if __name__ == "__main__":
    main()
