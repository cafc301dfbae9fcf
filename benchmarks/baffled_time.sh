#!/bin/bash
# Issue 26's time targets for the bundled baffled cylinder (docs/performance.md, "Ring baffles on
# the meridian path"): `analyze` at its own settings (at most 1 s wall) and `modes --accuracy 1e-8`
# (at most 2 s wall), REPEATS runs each, one line per run and the fastest. Usage:
#   bash benchmarks/baffled_time.sh [build/bin/sloshfem] [REPEATS (5)]
# Prints wall, user, sys [s], peak RSS [MB] and minor page faults; quote it with the load average.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/bin/sloshfem}
repeats=${2:-5}
tank=$here/data/tanks/baffled_cylinder.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-24s %4s %7s %7s %7s %8s %9s\n" run rep wall_s user_s sys_s rss_MB minflt
for run in "analyze" "modes --accuracy 1e-8"; do
  best=""
  for rep in $(seq "$repeats"); do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S %M %R" -o "$work/time" "$bin" $run "$tank" --quiet --out "$work/out" > /dev/null 2>&1 ||
      { echo "$run failed"; exit 1; }
    read -r wall user sys rss faults < "$work/time"
    printf "%-24s %4d %7.2f %7.2f %7.2f %8.1f %9d\n" "$run" "$rep" "$wall" "$user" "$sys" "$(echo "$rss / 1024" | bc -l)" "$faults"
    if [ -z "$best" ] || [ "$(echo "$wall < $best" | bc)" = 1 ]; then best=$wall; fi
    rm -rf "$work/out"
  done
  printf "%-24s %4s %7.2f\n" "$run" best "$best"
done
