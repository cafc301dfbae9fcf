#!/usr/bin/python3
"""sloshfem against FEniCSx on the same problem, side by side in one run.

Upright cylinder R = h = 1, water, 10 modes. FEniCSx (benchmarks/fenics_peer.py) runs in the
configurations a careful user would try: a uniform curved P2 mesh, and gmsh meshes graded from
the free surface with curved P2 and P3 elements, each on 1 and 2 MPI ranks, over a range of
surface sizes lc. sloshfem runs `modes --method 3d --accuracy A --order O` (--order, default auto). All runs are fresh processes,
one after the other; each row gives dofs, wall time, CPU time (user + sys of the process tree,
wait4), peak memory and the worst relative error of the first five distinct eigenvalues against
(k/R) tanh(k h/R).

The comparison per sloshfem row is with the FASTEST peer row at equal or better accuracy (worst
error at most sloshfem's): the ratio of its wall time to sloshfem's, and the same for CPU time.
Absolute times on a shared machine move by tens of percent; the ratios within one run are the
numbers to compare. --repeat N repeats the whole table N times (the acceptance of issue 27 asks
for three: --repeat 3), and a summary at the end lists every run's ratios.

Usage: /usr/bin/python3 benchmarks/fenics_compare.py [--bin build/bin/sloshfem]
       [--accuracy 1e-5 1e-6] [--order auto|1|2|3] [--repeat 1] [--quick]
The FEniCSx rows need python3-dolfinx-real, python3-slepc4py-real and python3-gmsh; without
them only the sloshfem rows are printed.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from performance import CYLINDER_10_MODES, cylinder_reference, distinct_errors  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TANK = CYLINDER_10_MODES


def timed(command):
    start = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    out, err = proc.stdout.read().decode(), proc.stderr.read().decode()
    return os.waitstatus_to_exitcode(status), out, err, wall, usage.ru_maxrss / 1024, usage.ru_utime + usage.ru_stime


def distinct_worst(values, reference, count=5):
    """Worst error of the first `count` distinct eigenvalues: computed values within 1e-3 of each
    other are one mode (split cos/sin pairs)."""
    distinct = []
    for x in sorted(values):
        if distinct and abs(x - distinct[-1][-1]) <= 1e-3 * x:
            distinct[-1].append(x)
        else:
            distinct.append([x])
    means = [sum(d) / len(d) for d in distinct]
    return max(abs(m - r) / r for m, r in zip(means[:count], reference[:count]))


# (label, element order, grade, surface sizes lc); grade 1 is uniform. The graded sizes reach
# from about 1e-4 to below 1e-6 on this cylinder. The P3 steps are fine near the requests (worst
# errors on 1 rank: lc 0.1 2.3e-5, 0.09 1.25e-5, 0.08 6.3e-6, 0.075 4.4e-6, 0.07 3.1e-6, 0.06
# 1.35e-6, 0.055 8.5e-7, 0.052 6.2e-7, 0.05 5e-7), so that the fastest peer row at equal or better accuracy is not one much
# more accurate (and slower) than needed.
PEER_CONFIGS = [
    ("uniform curved P2", 2, 1.0, [0.05]),
    ("graded curved P2", 2, 4.0, [0.06, 0.04, 0.028]),
    ("graded curved P3", 3, 4.0, [0.15, 0.1, 0.09, 0.08, 0.075, 0.07, 0.06, 0.055, 0.052, 0.05]),
]


def peer_rows(ranks_list, quick):
    rows = []
    peer = os.path.join(ROOT, "benchmarks", "fenics_peer.py")
    for label, order, grade, sizes in PEER_CONFIGS:
        for ranks in ranks_list:
            if grade == 1.0 and ranks > 1:
                continue
            for lc in sizes[:2] if quick else sizes:
                command = ["/usr/bin/python3", peer, str(lc), "10", str(order), str(grade)]
                if ranks > 1:
                    command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)] + command
                code, out, err, wall, peak, cpu = timed(command)
                name = f"FEniCSx {label}, {ranks} rank{'s' if ranks > 1 else ''}"
                if code != 0 or not out.strip():
                    print(f"{name} lc {lc}: not run ({err.strip().splitlines()[-1] if err.strip() else code})")
                    continue
                result = json.loads(out.strip().splitlines()[-1])
                rows.append((name, f"lc {lc}", result["dofs"], wall, cpu, peak,
                             distinct_worst(result["lambda"], reference_values())))
    return rows


def reference_values():
    return cylinder_reference(1.0, 1.0, 6)


def sloshfem_rows(binary, accuracies, order):
    rows = []
    with tempfile.TemporaryDirectory() as work:
        tank = os.path.join(work, "cylinder.yaml")
        with open(tank, "w") as f:
            f.write(TANK)
        for accuracy in accuracies:
            out_dir = os.path.join(work, "out_" + accuracy)
            code, _, err, wall, peak, cpu = timed([binary, "modes", tank, "--method", "3d", "--accuracy", accuracy,
                                                   "--order", order, "--out", out_dir, "--quiet"])
            if code != 0:
                print(f"sloshfem --accuracy {accuracy}: exit {code}: {err.strip()}")
                continue
            with open(os.path.join(out_dir, "results.json")) as f:
                results = json.load(f)
            worst, _, _ = distinct_errors(results["modes"], reference_values(), 5)
            rows.append((f"sloshfem (curved P{results['mesh']['order']}, CHOLMOD)", f"--accuracy {accuracy}",
                         results["mesh"]["dofs"], wall, cpu, peak, worst))
    return rows


def print_table(rows, load):
    """Prints the table; returns (sloshfem run, wall ratio, CPU ratio) per sloshfem row with a match."""
    ratios = []
    print(f"load average before the runs: {load:.1f} on {os.cpu_count()} cores")
    print("| code | run | dofs | wall s | CPU s (user+sys) | peak MB | worst error, first 5 distinct | "
          "fastest peer at equal or better accuracy | its wall / this wall | its CPU / this CPU |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    peers = [r for r in rows if r[0].startswith("FEniCSx")]
    for code, run, dofs, wall, cpu, peak, worst in rows:
        match, ratio, cpu_ratio = "-", "-", "-"
        if not code.startswith("FEniCSx") and peers:
            better = [p for p in peers if p[6] <= worst]
            if better:
                best = min(better, key=lambda p: p[3])
                match = f"{best[0]} {best[1]} ({best[6]:.2g})"
                ratio, cpu_ratio = f"{best[3] / wall:.1f}", f"{best[4] / cpu:.1f}"
                ratios.append((run, best[3] / wall, best[4] / cpu))
            else:
                match = "none reaches this accuracy"
        print(f"| {code} | {run} | {dofs} | {wall:.1f} | {cpu:.1f} | {peak:.0f} | {worst:.2g} | {match} | "
              f"{ratio} | {cpu_ratio} |")
    return ratios


def print_summary(runs):
    """The wall and CPU ratios to the fastest peer row of every run, one line per sloshfem request."""
    print("\nratio to the fastest peer at equal or better accuracy, run by run (wall; CPU):")
    for request in dict.fromkeys(r[0] for ratios in runs for r in ratios):
        walls = [f"{w:.2f}" for ratios in runs for r, w, _ in ratios if r == request]
        cpus = [f"{c:.2f}" for ratios in runs for r, _, c in ratios if r == request]
        print(f"  {request}: wall {', '.join(walls)}; CPU {', '.join(cpus)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "sloshfem"))
    parser.add_argument("--accuracy", nargs="*", default=["1e-5", "1e-6"])
    parser.add_argument("--order", default="auto", help="sloshfem's --order")
    parser.add_argument("--ranks", type=int, nargs="*", default=[1, 2])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="the two coarsest peer sizes only")
    args = parser.parse_args()
    # Warm FFCx's form cache (~/.cache/fenics) so that no row pays the one-time JIT compilation.
    for order in (2, 3):
        timed(["/usr/bin/python3", os.path.join(ROOT, "benchmarks", "fenics_peer.py"), "0.3", "4", str(order), "4"])
    runs = []
    for run in range(args.repeat):
        if args.repeat > 1:
            print(f"\nrun {run + 1} of {args.repeat}")
        load = os.getloadavg()[0]
        rows = peer_rows(args.ranks, args.quick) + sloshfem_rows(args.bin, args.accuracy, args.order)
        runs.append(print_table(rows, load))
    print_summary(runs)


if __name__ == "__main__":
    main()
