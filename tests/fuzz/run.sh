#!/usr/bin/env bash
# Builds and runs the clang fuzz/sanitizer project of tests/fuzz (docs/hardening.md).
#   run.sh build BUILD_DIR                  configure + build (fails if clang or libFuzzer is missing)
#   run.sh tests BUILD_DIR                  the parser-layer unit tests under ASan + UBSan
#   run.sh fuzz BUILD_DIR SECONDS [TARGET]  each target (tank_file, surface_file, profile_file,
#                                           vehicle_file, shard_file, level_file) for SECONDS on a
#                                           scratch copy of its seed corpus; any finding fails
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mode=${1:?usage: run.sh build|tests|fuzz BUILD_DIR [SECONDS [TARGET]]}
build=${2:?usage: run.sh build|tests|fuzz BUILD_DIR [SECONDS [TARGET]]}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
case "$mode" in
  build)
    if ! command -v clang++ > /dev/null; then
      echo "FAIL: clang++ not found: the fuzz and sanitizer tests need clang and libclang-rt-14-dev (tools/bootstrap.sh)" >&2
      exit 1
    fi
    mkdir -p "$build"
    if ! cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug > "$build/configure.log" 2>&1; then
      cat "$build/configure.log" >&2
      echo "FAIL: configuring tests/fuzz with clang++" >&2
      exit 1
    fi
    if ! cmake --build "$build" -j 2 > "$build/build.log" 2>&1; then
      tail -n 60 "$build/build.log" >&2
      echo "FAIL: building tests/fuzz (libFuzzer needs libclang-rt-14-dev)" >&2
      exit 1
    fi
    ;;
  tests)
    "$build/sanitized_parser_tests"
    ;;
  fuzz)
    seconds=${3:?fuzz needs SECONDS}
    targets=${4:-tank_file surface_file profile_file vehicle_file shard_file level_file}
    for target in $targets; do
      binary="$build/fuzz_$target"
      [ -x "$binary" ] || { echo "FAIL: $binary missing (run.sh build first)" >&2; exit 1; }
      scratch=$(mktemp -d)
      trap 'rm -rf "$scratch"' EXIT
      # New inputs go to the scratch directory; the seed corpus (crash regressions included) is read only.
      "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 -malloc_limit_mb=512 \
        -print_final_stats=1 -artifact_prefix="$build/crash-$target-" "$scratch" "$here/corpus/$target"
      rm -rf "$scratch"
      trap - EXIT
    done
    ;;
  *)
    echo "run.sh: unknown mode $mode" >&2
    exit 2
    ;;
esac
