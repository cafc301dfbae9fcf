#!/usr/bin/env bash
# Installs the missing Debian 12 packages (idempotent, non-interactive), then configures and
# builds sloshfem in build/ (Release with assertions kept on): the executable only, so that the main
# job can start at once; `bash tools/bootstrap.sh tests` also builds every test binary (the
# README's test command, .ci/run). chromium (headless, for the report
# screenshot test) needs none of its recommends; fonts-liberation gives it the usual sans fonts.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake make pkg-config libeigen3-dev libsuitesparse-dev libcgal-dev libceres-dev libspectra-dev
          libyaml-cpp-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev python3-jsonschema
          zlib1g-dev chromium fonts-liberation libopenblas0-pthread libopenblas-dev
          octave python3-numpy python3-scipy clang libclang-rt-14-dev)
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}" ||
    { $sudo_cmd apt-get update -q && $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"; }
fi

# The generic libblas.so.3 / liblapack.so.3 that the build links must be OpenBLAS at run time (ATLAS,
# pulled in by the -dev packages, factorises about 3x slower; the reference BLAS is slower still).
for lib in libblas.so.3 liblapack.so.3; do
  name="$lib-$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)"
  target=$(update-alternatives --list "$name" 2>/dev/null | grep openblas-pthread | head -n 1 || true)
  if [ -n "$target" ] && [ "$(readlink -f "/etc/alternatives/$name")" != "$(readlink -f "$target")" ]; then
    echo "bootstrap: pointing $lib at OpenBLAS ($target)" >&2
    ${sudo_cmd:-} update-alternatives --set "$name" "$target" >&2
  fi
done

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$(nproc)" --target sloshfem >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "bootstrap: built build/bin/sloshfem" >&2
if [ "${1:-}" = "tests" ]; then
  cmake --build build -j "$(nproc)" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
  echo "bootstrap: built the test binaries" >&2
fi
