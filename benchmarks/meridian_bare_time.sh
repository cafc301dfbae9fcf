#!/bin/bash
# Issue 26's time acceptance for bare tanks of revolution: `sloshfem modes T --order auto
# --accuracy A --modes 40` on the sphere R = 1 filled to 0.25, 1.0 and 1.75 R, the bundled cylinder
# and capsule at 1e-8, and the sphere at 1.75 R at 1e-10. One row per case and repeat: wall, user +
# sys CPU and peak resident memory of the whole command (files written), the order that ran and
# the largest error estimate. The true errors of the same runs are the tables of
# `build/bin/meridian_convergence sphere bundled`.
# Usage: bash benchmarks/meridian_bare_time.sh [build/bin/sloshfem] [repeats, default 3]
# (about 40 s per repeat on a quiet 2-core machine).
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/bin/sloshfem}
repeats=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for h in 0.25 1.0 1.75; do
  cat > "$work/sphere_$h.yaml" <<EOF
tank: {shape: sphere, radius: 1.0}
fill: {height: $h}
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
EOF
done
printf "%-22s %8s %4s %8s %8s %8s %8s %3s %10s\n" case accuracy rep wall_s user_s sys_s cpu_s p max_est
while read -r tank accuracy; do
  file=$work/$tank
  [ -f "$file" ] || file=$here/data/tanks/$tank
  for ((r = 1; r <= repeats; ++r)); do
    rm -rf "$work/out"
    /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$bin" modes "$file" --order auto --accuracy "$accuracy" \
      --modes 40 --quiet --out "$work/out" > /dev/null 2> "$work/err" || { echo "$tank failed: $(cat "$work/err")"; continue; }
    read -r wall user sys rss < "$work/time"
    read -r order est < <(python3 -c "
import json; d = json.load(open('$work/out/results.json'))
print(d['meridian']['order'], '%.2e' % max(m['relative_error_estimate'] for m in d['modes']))" 2> /dev/null || echo "- -")
    printf "%-22s %8s %4d %8s %8s %8s %8.2f %3s %10s  %s MB\n" "${tank%.yaml}" "$accuracy" "$r" "$wall" "$user" "$sys" \
      "$(echo "$user + $sys" | bc)" "$order" "$est" "$((rss / 1024))"
  done
done <<'CASES'
sphere_0.25.yaml 1e-8
sphere_1.0.yaml 1e-8
sphere_1.75.yaml 1e-8
cylinder.yaml 1e-8
capsule.yaml 1e-8
sphere_1.75.yaml 1e-10
CASES
