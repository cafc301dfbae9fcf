#!/bin/bash
# Issue 26's time targets on the meridian path, each command REPEATS times, one row per run:
#  - `modes T --accuracy A --modes 40` on the sphere R = 1 filled to 0.25, 1.0 and 1.75 R and the
#    bundled cylinder and capsule at 1e-8 (at most 1 s wall), the sphere at 1.75 R at 1e-10 (5 s);
#  - the bundled baffled cylinder: `analyze` at its own settings (1 s) and `modes --accuracy 1e-8`
#    (2 s).
# Columns: wall, user, sys and user + sys [s], peak resident memory, minor page faults, the order
# that ran and the largest error estimate. The true errors of the same runs are the tables of
# `build/bin/meridian_convergence sphere bundled baffles`. Quote it with the load average.
# Usage: bash benchmarks/meridian_time_targets.sh [build/bin/sloshfem] [REPEATS, default 3]
# (about 45 s per repeat on a quiet 2-core machine).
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
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-18s %-30s %4s %7s %7s %7s %7s %7s %8s %3s %10s\n" tank command rep wall_s user_s sys_s cpu_s rss_MB minflt p max_est
while read -r tank command; do
  file=$work/$tank
  [ -f "$file" ] || file=$here/data/tanks/$tank
  for ((r = 1; r <= repeats; ++r)); do
    rm -rf "$work/out"
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S %M %R" -o "$work/time" "$bin" $command "$file" --quiet --out "$work/out" \
      > /dev/null 2> "$work/err" || { echo "$tank $command failed: $(cat "$work/err")"; continue; }
    read -r wall user sys rss faults < "$work/time"
    read -r order est < <(python3 -c "
import json; d = json.load(open('$work/out/results.json'))
print(d['meridian']['order'], '%.2e' % max(m['relative_error_estimate'] for m in d['modes']))" 2> /dev/null || echo "- -")
    printf "%-18s %-30s %4d %7s %7s %7s %7.2f %7d %8s %3s %10s\n" "${tank%.yaml}" "$command" "$r" "$wall" "$user" \
      "$sys" "$(echo "$user + $sys" | bc)" "$((rss / 1024))" "$faults" "$order" "$est"
  done
done <<'CASES'
sphere_0.25.yaml modes --accuracy 1e-8 --modes 40
sphere_1.0.yaml modes --accuracy 1e-8 --modes 40
sphere_1.75.yaml modes --accuracy 1e-8 --modes 40
cylinder.yaml modes --accuracy 1e-8 --modes 40
capsule.yaml modes --accuracy 1e-8 --modes 40
sphere_1.75.yaml modes --accuracy 1e-10 --modes 40
baffled_cylinder.yaml analyze
baffled_cylinder.yaml modes --accuracy 1e-8
CASES
