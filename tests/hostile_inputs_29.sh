#!/usr/bin/env bash
# Hostile inputs, round of issue 29 (docs/hardening-inputs.md, second table): revolution profiles,
# shapes at the range limits, internals, vehicle files and schedules, --shard, merge, output
# directories, option grammar, and shallow and nearly full fills of every shape. Prints a Markdown
# table like tests/hostile_inputs.sh: input, expected and actual exit code, wall time, peak memory
# (/usr/bin/time -v), first stderr line; a refusal (exit 2) over HOSTILE_SECONDS (1 s) or 200 MB,
# a wrong exit code, or a file left behind in a refused run's --out is marked FAIL. Exit 1 when a
# row fails. HOSTILE_FILLS=0 leaves out the fill rows (they mesh; tests/test_hostile_inputs.cpp).
#   tests/hostile_inputs_29.sh [SLOSHFEM_BINARY]
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(realpath "${1:-$here/build/bin/sloshfem}")
[ -x "$bin" ] || { echo "no executable $bin" >&2; exit 2; }
limit=${HOSTILE_SECONDS:-1.0}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
n=0

echo "| # | input | expected | exit | time [s] | peak [MB] | message |"
echo "|---|---|---|---|---|---|---|"
# row EXPECTED DESCRIPTION -- sloshfem arguments... (the run's --out, if any, is checked empty on exit 2)
row() {
  local expected=$1 what=$2
  shift 3
  n=$((n + 1))
  local start end code seconds peak message verdict="" out=""
  local args=("$@")
  for ((i = 0; i < ${#args[@]}; ++i)); do [ "${args[i]}" = "--out" ] && out=${args[i + 1]:-}; done
  start=$(date +%s.%N)
  timeout 120 /usr/bin/time -v -o time.log "$bin" "$@" > stdout.log 2> stderr.log < /dev/null
  code=$?
  end=$(date +%s.%N)
  seconds=$(echo "$end - $start" | bc)
  peak=$(awk '/Maximum resident set size/ {printf "%.0f", $6 / 1024}' time.log)
  grep -q "Command terminated by signal" time.log && code="signal $(awk '/terminated by signal/ {print $5}' time.log)"
  [ "$code" = 124 ] && code="timeout"
  message=$(grep -v '^warning' stderr.log | head -n 1 | cut -c 1-150 | sed 's/|/\\|/g' | tr -d '\000-\010\013-\037')
  [ "$code" = "$expected" ] || verdict="FAIL "
  if [ "$expected" = 2 ]; then
    (( $(echo "$seconds > $limit" | bc) )) && verdict="FAIL(slow) "
    [ "${peak:-0}" -gt 200 ] && verdict="FAIL(memory) "
    if [ -n "$out" ] && [ -d "$out" ] && [ -z "${keep_out:-}" ]; then
      left=$(find "$out" -mindepth 1 ! -name .sloshfem.lock ! -path "$out/levels" -print -quit 2>/dev/null)
      [ -n "$left" ] && verdict="FAIL(left $(basename "$left")) "
    fi
  fi
  [ -n "$verdict" ] && failures=$((failures + 1))
  printf '| %d | %s | %s | %s%s | %.2f | %s | %s |\n' "$n" "$what" "$expected" "$verdict" "$code" "$seconds" "$peak" "$message"
}
liquid='liquid: {density: 1000}'
tank() { printf 'tank: %s\nfill: %s\n%s\n%s\n' "$1" "$2" "$liquid" "${4:-}" > "$3"; }
Q=(--quiet --size 0.25 --modes 4)

# --- revolution profiles ---
mkdir -p profdir; mkfifo prof.fifo
printf '0 0\n0 1\n1 1\n1 0\n' > prof_ok.txt
for f in profdir prof.fifo /dev/zero; do
  printf 'tank: {shape: revolution, profile: %s}\nfill: {fraction: 0.5}\n%s\n' "$f" "$liquid" > "p_$(basename "$f").yaml"
done
row 2 "profile file is a directory" -- mesh p_profdir.yaml "${Q[@]}"
row 2 "profile file is a FIFO" -- mesh p_prof.fifo.yaml "${Q[@]}"
row 2 "profile file /dev/zero" -- mesh p_zero.yaml "${Q[@]}"
truncate -s 1G prof_big.txt
printf 'tank: {shape: revolution, profile: prof_big.txt}\nfill: {fraction: 0.5}\n%s\n' "$liquid" > p_big.yaml
row 2 "1 GiB sparse profile file" -- mesh p_big.yaml "${Q[@]}"
profile_case() {  # description, file content
  printf '%b' "$2" > pc.txt
  printf 'tank: {shape: revolution, profile: pc.txt}\nfill: {fraction: 0.5}\n%s\n' "$liquid" > pc.yaml
  row 2 "$1" -- mesh pc.yaml "${Q[@]}"
}
profile_case "profile coordinate 1e200" '0 0\n0 1e200\n1 1\n1 0\n'
profile_case "profile coordinate 1e6 (over 1e5 m)" '0 0\n0 1e6\n1 1\n1 0\n'
profile_case "profile with a NUL byte" '0 0\n0 1\x00junk\n1 1\n1 0\n'
profile_case "profile hex float 0x1p0" '0 0\n0 0x1p0\n1 1\n1 0\n'
profile_case "profile of comments only" '# nothing\n\n'
profile_case "profile line of three numbers" '0 0 0\n0 1\n1 0\n'
profile_case "profile r < 0" '0 0\n0 -1\n1 -1\n1 0\n'
printf 'tank: {shape: revolution, profile: [[0, 0], [0, 1e6], [1, 1], [1, 0]]}\nfill: {fraction: 0.5}\n%s\n' "$liquid" > pin.yaml
row 2 "inline profile point 1e6" -- mesh pin.yaml "${Q[@]}"
python3 -c "
import math
n = 100000
with open('zig.txt', 'w') as f:
    f.write('0 0\n')
    for i in range(n): f.write('%r %r\n' % (2.0 * i / n, 1.0 + 0.2 * (i % 2)))
    f.write('2 0\n')"
printf 'tank: {shape: revolution, profile: zig.txt}\nfill: {height: 5}\n%s\n' "$liquid" > zig.yaml
row 2 "1e5-point zigzag profile, fill above the top" -- mesh zig.yaml "${Q[@]}"

# --- every length of every shape in range ---
row_shape() { tank "$2" '{fraction: 0.5}' s.yaml; row 2 "$1" -- mesh s.yaml "${Q[@]}"; }
row_shape "cone radius 1e308" '{shape: cone, radius: 1e308, top_radius: 1, length: 1}'
row_shape "cone length 1e308" '{shape: cone, radius: 1, top_radius: 1, length: 1e308}'
row_shape "cone top_radius 1e-300" '{shape: cone, radius: 1, top_radius: 1e-300, length: 1}'
row_shape "torus major_radius 1e200" '{shape: torus, major_radius: 1e200, minor_radius: 0.3}'
row_shape "torus major_radius 1e30" '{shape: torus, major_radius: 1e30, minor_radius: 0.3}'
row_shape "torus minor_radius [1e6, 1]" '{shape: torus, major_radius: 2, minor_radius: [1e6, 1]}'
row_shape "torus minor_radius 1e-9" '{shape: torus, major_radius: 2, minor_radius: 1e-9}'
row_shape "ellipsoid semi_axes [1e6, 1, 1]" '{shape: ellipsoid, semi_axes: [1e6, 1, 1]}'
row_shape "box size [1e-5, 1, 1]" '{shape: box, size: [1e-5, 1, 1]}'
row_shape "capsule length 1e300" '{shape: capsule, radius: 1, length: 1e300}'

# --- internals ---
row_int() { printf 'tank: {shape: cylinder, radius: 1, length: 2}\ninternals:\n%b\nfill: {height: 1.5}\n%s\n' "$2" "$liquid" > i.yaml; row 2 "$1" -- mesh i.yaml "${Q[@]}"; }
row_int "ring baffle thickness 1e200" '  - {type: ring_baffle, height: 0.5, inner_radius: 0.8, thickness: 1e200}'
row_int "ring baffle inner_radius -1" '  - {type: ring_baffle, height: 0.5, inner_radius: -1, thickness: 0.03}'
row_int "ring baffle above the top" '  - {type: ring_baffle, height: 5, inner_radius: 0.8, thickness: 0.03}'
row_int "solid file /dev/zero" '  - {type: solid, file: /dev/zero}'
row_int "internals not a list" '  {type: disc}'

# --- vehicle files and schedules ---
mkdir -p vdir
cat > v.yaml << 'EOF2'
body: {mass: 100.0, cg: [0, 0, 0], inertia: [[10, 0, 0], [0, 10, 0], [0, 0, 10]]}
tanks:
  - name: a
    tank:
      tank: {shape: sphere, radius: 0.5}
      liquid: {density: 1000.0}
      mesh: {size: 0.25}
      analysis: {modes: 4}
    fill: {fraction: 0.5}
schedule:
  - {time: 0.0, acceleration: [0, 0, -9.81], fill: {a: {fraction: 0.5}}}
  - {time: 1.0, acceleration: [0, 0, -9.81], fill: {a: {fraction: 1.5}}}
EOF2
row 2 "vehicle file /dev/zero" -- vehicle /dev/zero --quiet --out vdir
row 2 "schedule whose last row is above the top" -- vehicle v.yaml --schedule --quiet --out vdir
python3 -c "
rows = ''.join('  - {time: %d.0, acceleration: [0, 0, -9.81], fill: {a: {fraction: 0.5}}}\n' % i for i in range(20000))
head = open('v.yaml').read().split('schedule:')[0]
open('v20k.yaml', 'w').write(head + 'schedule:\n' + rows)"
row 2 "schedule of 20,000 rows" -- vehicle v20k.yaml --schedule --quiet --out vdir
head -n 9 v.yaml > vnom.yaml
row 2 "vehicle --max-memory 1M" -- vehicle vnom.yaml --max-memory 1M --quiet --out vdir
row 2 "vehicle --max-memory garbage" -- vehicle vnom.yaml --max-memory lots --quiet --out vdir
row 2 "vehicle --out /dev/null (before the analysis)" -- vehicle vnom.yaml --quiet --out /dev/null
row 2 "vehicle --shard without --schedule" -- vehicle vnom.yaml --shard 1/2 --quiet --out vdir
printf 'vehicle: {name: "bad\xff\xfename"}\n' > vbad.yaml; tail -n +1 vnom.yaml >> vbad.yaml
row 0 "vehicle.name with invalid UTF-8" -- vehicle vbad.yaml --quiet --out vbad_out

# --- --shard and option grammar ---
printf 'tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n%s\nmesh: {size: 0.4}\nanalysis: {modes: 4}\n' "$liquid" > sphere.yaml
mkdir -p sdir
row 2 "--shard 1/4294967297" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --shard 1/4294967297 --quiet --out sdir
row 2 "--shard 0x1/2" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --shard 0x1/2 --quiet --out sdir
row 2 "--shard ' 1/2'" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --shard ' 1/2' --quiet --out sdir
row 2 "--shard 3/2" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --shard 3/2 --quiet --out sdir
row 2 "--fill 0.1:0.9:1e-300 (level count overflows)" -- sweep sphere.yaml --fill 0.1:0.9:1e-300 --quiet --out sdir
row 2 "--fill hex 0x1p-3:0.9:0.1" -- sweep sphere.yaml --fill 0x1p-3:0.9:0.1 --quiet --out sdir
row 2 "--fill 0.1:0.9:0.1:0.2" -- sweep sphere.yaml --fill 0.1:0.9:0.1:0.2 --quiet --out sdir
row 2 "--fill 0.1:inf:0.1" -- sweep sphere.yaml --fill 0.1:inf:0.1 --quiet --out sdir
row 2 "--level-time 0" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --level-time 0 --quiet --out sdir
row 2 "--level-time abc" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --level-time abc --quiet --out sdir
row 2 "sweep --max-memory 1M (every level checked first)" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --max-memory 1M --quiet --out sdir
row 2 "sweep --max-memory garbage" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --max-memory lots --quiet --out sdir
row 2 "sweep whose last level is refused (mode count, 3-D path)" -- sweep sphere.yaml --fill 0.2:0.9:0.35 --modes 900 --method 3d --quiet --out sdir

# --- merge ---
shard() {  # dir, json text of shard.json
  mkdir -p "$1/levels"; printf '%s' "$2" > "$1/shard.json"
}
ctx='"context": {"tank": "t.yaml", "gravity": [0, 0, -9.81], "by_fraction": true, "fills": [0.5], "gravity_levels": []}'
shard m1 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 1, "levels": 400000000, '"$ctx"'}'
row 2 "merge: shard.json claiming 4e8 levels" -- merge m1 --out mout --quiet
shard m2 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 1, "levels": 1, "context": {"tank": "t.yaml", "gravity": [1], "by_fraction": true, "fills": [0.5], "gravity_levels": []}}'
printf '{"schema": "sloshfem.level/1", "kind": "sweep", "input_hash": "h", "index": 0, "payload": {"head": [0.5, 1, 1], "tail": [1,1,1,1,1,1,1,1,1], "oscillators": []}}' > m2/levels/level_00000.json
row 2 "merge: context.gravity of 1 item" -- merge m2 --out mout --quiet
shard m3 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 1, "levels": 1, '"$ctx"'}'
printf '{"schema": "sloshfem.level/1", "input_hash": "h", "payload": {}}' > m3/levels/level_00000.json
row 2 "merge: level file without index" -- merge m3 --out mout --quiet
shard m4 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 1, "levels": 1, '"$ctx"'}'
printf '{"schema": "sloshfem.level/1", "input_hash": "h", "index": 0, "payload": {"head": [], "tail": [], "oscillators": []}}' > m4/levels/level_00000.json
row 2 "merge: payload with empty head and tail" -- merge m4 --out mout --quiet
mkdir -p m5; mkfifo m5/shard.json
row 2 "merge: shard.json is a FIFO" -- merge m5 --out mout --quiet
mkdir -p m6; ln -s /dev/zero m6/shard.json
row 2 "merge: shard.json links to /dev/zero" -- merge m6 --out mout --quiet
shard m7 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 1, "levels": 1, '"$ctx"'}'
ln -s /dev/zero m7/levels/level_00000.json
row 2 "merge: level file links to /dev/zero" -- merge m7 --out mout --quiet
cp -r m4 m8; printf '{"schema": "sloshfem.level/1", "input_hash": "h", "index": 0, "payload": {"head": [0.5, 1, 1], "tail": [1,1,1,1,1,1,1,1,1], "oscillators": []}}' > m8/levels/level_00000.json
keep_out=1 row 2 "merge --out one of its inputs" -- merge m8 --out m8 --quiet
keep_out=1 row 2 "merge --out inside one of its inputs" -- merge m8 --out m8/levels/x --quiet
shard m9 '{"schema": "sloshfem.shard/1", "kind": "sweep", "input_hash": "h", "shard": 1, "shards": 4, "levels": 4, "context": {}}'
row 2 "merge: shards 2, 3 and 4 of 4 missing (named together)" -- merge m9 --out mout --quiet
row 2 "merge without --out" -- merge m8 --quiet
python3 -c "open('m10.json', 'w').write('{\"pad\": \"' + 'x' * (2 << 20) + '\"}')"; mkdir -p m10; mv m10.json m10/shard.json
row 2 "merge: shard.json of 2 MiB" -- merge m10 --out mout --quiet
row 2 "merge: the same shard given twice" -- merge m3 m3 --out mout --quiet

# --- output directories ---
mkdir -p o1 elsewhere; ln -s "$work/elsewhere" o1/levels
keep_out=1 row 2 "sweep into DIR whose levels/ links elsewhere" -- sweep sphere.yaml --fill 0.5:0.5:0.1 --quiet --out o1
long=$(python3 -c "print('d' * 131000)")
row 2 "--out of 131,000 characters" -- sweep sphere.yaml --fill 0.5:0.5:0.1 --quiet --out "$long"
mkfifo o_fifo
row 2 "--out is a FIFO" -- sweep sphere.yaml --fill 0.5:0.5:0.1 --quiet --out o_fifo
mkdir -p o2; exec 9> o2/.sloshfem.lock; flock -n 9
keep_out=1 row 2 "sweep into a locked DIR" -- sweep sphere.yaml --fill 0.5:0.5:0.1 --quiet --out o2
keep_out=1 row 2 "vehicle into a locked DIR" -- vehicle vnom.yaml --quiet --out o2
keep_out=1 row 2 "merge into a locked DIR" -- merge m8 --out o2 --quiet
exec 9>&-
mkdir -p o3; ln -s /dev/zero o3/.sloshfem-manifest
row 0 "mesh into DIR whose manifest links to /dev/zero" -- mesh sphere.yaml --quiet --out o3
mkdir -p o4; mkfifo o4/.sloshfem-manifest
row 0 "mesh into DIR whose manifest is a FIFO" -- mesh sphere.yaml --quiet --out o4
mkdir -p o5; mkfifo o5/.sloshfem.lock
keep_out=1 row 2 "lock file is a FIFO" -- mesh sphere.yaml --quiet --out o5

# --- issue 29, second part: surface files, internals, mode counts and aspect ratios decided up front ---
python3 - <<'PY'
import struct
with open('same_vertex.obj', 'w') as f:
    f.write('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf ' + ' '.join(['1'] * 8000000) + '\n')
with open('long_faces.ply', 'wb') as f:
    f.write(b'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n'
            b'property float z\nelement face 16\nproperty list int int vertex_indices\nend_header\n')
    for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]: f.write(struct.pack('<3f', *p))
    for i in range(16): f.write(struct.pack('<i', 999999) + struct.pack('<999999i', *([0, 1, 2] * 333333)))
tet = '0 0 0\n1 0 0\n0 1 0\n0 0 1\n'
head = 'element vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n'
open('empty_element.ply', 'w').write('ply\nformat ascii 1.0\nelement junk 1000000000000000000\n' + head + tet + '3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n')
open('huge_vertex.ply', 'w').write('ply\nformat ascii 1.0\nelement vertex 1000000000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' + tet)
open('half_index.ply', 'w').write('ply\nformat ascii 1.0\n' + head + tet + '3 0 2 0.5\n3 0 1 3\n3 0 3 2\n3 1 2 3\n')
open('count47.ply', 'w').write('ply\nformat ascii 1.0\n' + head + tet + '4.7 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n')
def cube(o, s, inward):
    V = [(o[0] + s * (i >> 2), o[1] + s * ((i >> 1) & 1), o[2] + s * (i & 1)) for i in range(8)]
    F = [(0,1,3),(0,3,2),(4,6,7),(4,7,5),(0,4,5),(0,5,1),(2,3,7),(2,7,6),(0,2,6),(0,6,4),(1,5,7),(1,7,3)]
    return V, [(a, c, b) for a, b, c in F] if inward else F
parts = [cube((0, 0, 0), 10, False)] + [cube((0.3 + 0.44 * (i % 22), 0.3 + 0.44 * (i // 22 % 22), 0.3 + 0.44 * (i // 484)), 0.2, True) for i in range(10000)] + [cube((20, 0, 0), 1, False)]
V, F = [], []
for pv, pf in parts:
    F += [(a + len(V), b + len(V), c + len(V)) for a, b, c in pf]; V += pv
open('cavities.off', 'w').write('OFF\n%d %d 0\n' % (len(V), len(F)) + ''.join('%g %g %g\n' % v for v in V) + ''.join('3 %d %d %d\n' % t for t in F))
bar = 'OFF\n8 12 0\n' + ''.join('%g %g %g\n' % ((1.3 if i & 1 else -1.3), (0.05 if i & 2 else -0.05), (0.05 if i & 4 else -0.05)) for i in range(8))
for q in ['0 2 3 1', '4 5 7 6', '0 1 5 4', '2 6 7 3', '0 4 6 2', '1 3 7 5']:
    a, b, c, d = q.split(); bar += '3 %s %s %s\n3 %s %s %s\n' % (a, b, c, a, c, d)
open('bar.off', 'w').write(bar)
cv, cf = cube((0, -0.2, 0.6), 0.4, False)
open('cube.off', 'w').write('OFF\n8 12 0\n' + ''.join('%g %g %g\n' % v for v in cv) + ''.join('3 %d %d %d\n' % t for t in cf))
open('rings100.txt', 'w').write(''.join('  - {type: ring_baffle, height: %g, inner_radius: 0.8, thickness: 0.005}\n' % (0.02 * i) for i in range(1, 100)) + '  - {type: ring_baffle, height: 5, inner_radius: 0.8, thickness: 0.005}\n')
open('discs300.txt', 'w').write(''.join('  - {type: disc, height: %g, outer_radius: 0.5, thickness: 0.004}\n' % (0.008 * i) for i in range(1, 301)))
PY
row_surface() { tank "{shape: surface, file: $2}" '{fraction: 0.5}' sf.yaml; row "$3" "$1" -- mesh sf.yaml "${Q[@]}"; }
row_surface "OBJ face of 8e6 copies of one vertex" same_vertex.obj 2
row_surface "binary PLY, 16 faces of 999,999 indices" long_faces.ply 2
row_surface "PLY element of 1e18 items without properties (no data: passed over)" empty_element.ply 0
row_surface "PLY vertex element of 1e18 items in a 150-byte file" huge_vertex.ply 2
row_surface "ASCII PLY face index 0.5" half_index.ply 2
row_surface "ASCII PLY list count 4.7" count47.ply 2
row_surface "OFF with 10,000 cavities and a separate body" cavities.off 2
row_int "100 rings, the last above the top" "$(cat rings100.txt)"
row_int "300 discs" "$(cat discs300.txt)"
row_int "two ring baffles whose faces touch" '  - {type: ring_baffle, height: 0.5, inner_radius: 0.8, thickness: 0.03}\n  - {type: ring_baffle, height: 0.53, inner_radius: 0.8, thickness: 0.03}'
row_int "a disc 1e-5 m from the wall" '  - {type: disc, height: 0.5, outer_radius: 0.99999, thickness: 0.03}'
printf 'tank: {shape: cylinder, radius: 10000, length: 20000}\ninternals:\n  - {type: ring_baffle, height: 5000, inner_radius: 8000, thickness: 1e-4}\nfill: {height: 10000}\n%s\n' "$liquid" > tiny_ring.yaml
row 2 "a 1e-4 m ring in an R = 1e4 m tank" -- mesh tiny_ring.yaml --quiet
printf 'tank: {shape: torus, major_radius: 1.2, minor_radius: 0.3}\ninternals:\n  - {type: solid, file: bar.off}\nfill: {fraction: 0.5}\n%s\n' "$liquid" > torus_bar.yaml
row 2 "an OFF bar through a torus's hole" -- mesh torus_bar.yaml --quiet
row 2 "--modes 1000 on the box (3-D path, default sizing)" -- modes "$here/data/tanks/box.yaml" --modes 1000 --quiet --out mdir
tank '{shape: ellipsoid, semi_axes: [1, 1, 0.001]}' '{fraction: 0.5}' ell.yaml
row 2 "oblate ellipsoid 1:1000" -- modes ell.yaml --quiet --out edir
tank '{shape: ellipsoid, semi_axes: [0.001, 0.002, 1]}' '{fraction: 0.5}' ell2.yaml
row 2 "prolate ellipsoid 1:1000" -- modes ell2.yaml --quiet --out edir
row 2 "900 modes on the meridian sphere at P2, 20 s budget" -- modes "$here/data/tanks/sphere.yaml" --order 2 --modes 900 --time-limit 20 --quiet --out mdir
row 2 "300 modes at 1e-7 on the meridian cylinder at P2" -- modes "$here/data/tanks/cylinder.yaml" --order 2 --modes 300 --accuracy 1e-7 --quiet --out mdir
printf 'tank: {shape: cylinder, radius: 1, length: 2}\ninternals:\n  - {type: solid, file: cube.off}\n  - {type: ring_baffle, height: 0.585, inner_radius: 0.3, thickness: 0.03}\nfill: {height: 1.5}\n%s\n' "$liquid" > cube_ring.yaml
row 2 "a solid cube resting on a ring baffle" -- mesh cube_ring.yaml --quiet

# --- shallow and nearly full fills on every shape (mesh only; exit 0: meshed) ---
if [ "${HOSTILE_FILLS:-1}" = 1 ]; then
  shapes=("box:{shape: box, size: [2, 1, 1]}" "sphere:{shape: sphere, radius: 1}"
          "horizontal cylinder:{shape: cylinder, radius: 0.5, length: 2, origin: [-1, 0, 0], axis: [1, 0, 0]}"
          "upright cylinder:{shape: cylinder, radius: 1, length: 2}" "capsule:{shape: capsule, radius: 0.5, length: 1}"
          "ellipsoid:{shape: ellipsoid, semi_axes: [1, 0.6, 0.4]}" "torus:{shape: torus, major_radius: 1.2, minor_radius: 0.3}"
          "cone:{shape: cone, radius: 1, top_radius: 0.3, length: 1.5}")
  for entry in "${shapes[@]}"; do
    name=${entry%%:*}; spec=${entry#*:}
    tank "$spec" '{fraction: 0.01}' f.yaml 'mesh: {order: 2}'
    row 0 "$name at fill fraction 0.01 (mesh, default sizing)" -- mesh f.yaml --quiet --out fo
    tank "$spec" '{fraction: 0.999}' f.yaml 'mesh: {order: 2}'
    row 0 "$name at fill fraction 0.999 (mesh --size 0.25)" -- mesh f.yaml --size 0.25 --quiet --out fo
  done
fi

echo
echo "$n inputs, $failures failing"
[ "$failures" -eq 0 ]
