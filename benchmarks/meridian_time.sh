#!/bin/bash
# The table of docs/hardening.md, "Time budget of the meridian path": for each case, the prediction
# of io/pipeline/meridian_time.cpp (read from the refusal at --time-limit 0.001) next to a real run's
# mesh counts and times, to refit kDenseSecondsPerCube and kPotentialSecondsPerNodeMode on another
# machine. Usage: bash benchmarks/meridian_time.sh [build/bin/sloshfem]. Takes about 25 min (the
# 1e-8 sphere about 15). Columns: estimated / real triangles, free-surface nodes, azimuthal numbers;
# predicted s; wall, user + sys and modes-stage seconds of the run.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/bin/sloshfem}
tanks=$here/data/tanks
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-42s %8s %8s %6s %6s %6s %4s %8s %8s %8s %8s\n" case est_tri tri est_nG nG est_M M pred_s wall_s cpu_s modes_s
while read -r tank args; do
  # shellcheck disable=SC2086
  msg=$("$bin" modes "$tanks/$tank" $args --time-limit 0.001 --quiet --out "$work/p" 2>&1)
  read -r et eg em ep < <(echo "$msg" | sed -E 's/.*about ([0-9.e+]+) meridian triangles of order [0-9], ([0-9.e+]+) free-surface nodes and ([0-9.e+]+) azimuthal numbers, predicted ([0-9.e+]+) s.*/\1 \2 \3 \4/')
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$bin" modes "$tanks/$tank" $args --time-limit 1e5 --quiet --out "$work/r" > /dev/null 2>&1
  read -r wall user sys < "$work/time"
  read -r tri nG M tm < <(python3 -c "
import json; d = json.load(open('$work/r/results.json')); m = d['meridian']
print(m['triangles'], m['free_surface_nodes'], d['modal_solver']['operator_applications'], round(d['timings']['modes'], 2))" 2> /dev/null || echo "- - - -")
  printf "%-42s %8s %8s %6s %6s %6s %4s %8s %8s %8.2f %8s\n" "$tank $args" "$et" "$tri" "$eg" "$nG" "$em" "$M" "$ep" "$wall" "$(echo "$user + $sys" | bc)" "$tm"
  rm -rf "$work/p" "$work/r"
done <<'CASES'
sphere.yaml --modes 100
sphere.yaml --modes 300
sphere.yaml --modes 600
sphere.yaml --modes 900
cylinder.yaml --modes 300
cylinder.yaml --modes 900
sphere.yaml --modes 100 --accuracy 1e-8
capsule.yaml --modes 500
conical_bulkhead.yaml --modes 300
CASES
