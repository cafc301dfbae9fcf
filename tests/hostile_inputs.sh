#!/usr/bin/env bash
# Hostile and malformed inputs through the sloshfem executable (issue 14, docs/hardening.md).
# Prints a Markdown table: input, expected and actual exit code, wall time, peak memory
# (/usr/bin/time -v) and the first line of stderr; rows that miss the exit code, or refuse in
# more than 1 s or 200 MB, are marked FAIL. Exit status 1 when any row fails.
#   tests/hostile_inputs.sh [SLOSHFEM_BINARY]
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(realpath "${1:-$here/build/bin/sloshfem}")
[ -x "$bin" ] || { echo "no executable $bin" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0

echo "| # | input | expected | exit | time [s] | peak [MB] | message |"
echo "|---|---|---|---|---|---|---|"
n=0
# row EXPECTED DESCRIPTION -- sloshfem arguments...
row() {
  local expected=$1 what=$2
  shift 3
  n=$((n + 1))
  local start end code seconds peak message verdict=""
  start=$(date +%s.%N)
  /usr/bin/time -v -o time.log "$bin" "$@" > stdout.log 2> stderr.log < /dev/null
  code=$?
  end=$(date +%s.%N)
  seconds=$(echo "$end - $start" | bc)
  peak=$(awk '/Maximum resident set size/ {printf "%.0f", $6 / 1024}' time.log)
  grep -q "Command terminated by signal" time.log && code="signal $(awk '/terminated by signal/ {print $5}' time.log)"
  message=$(grep -v '^warning' stderr.log | head -n 1 | cut -c 1-150 | sed 's/|/\\|/g')
  [ "$code" = "$expected" ] || verdict="FAIL "
  if [ "$expected" = 2 ]; then
    (( $(echo "$seconds > 1.0" | bc) )) && verdict="FAIL(slow) "
    [ "${peak:-0}" -gt 200 ] && verdict="FAIL(memory) "
  fi
  [ -n "$verdict" ] && failures=$((failures + 1))
  printf '| %d | %s | %s | %s%s | %.2f | %s | %s |\n' "$n" "$what" "$expected" "$verdict" "$code" "$seconds" "$peak" "$message"
}

liquid='liquid: {density: 1000}'
base() { printf 'tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 1}\n%s\n%s\n' "$liquid" "$1" > "$2"; }
yaml() { printf '%b' "$1" > "$2"; }
stl_cube() {  # side, name: an ASCII STL cube [0, side]^3
  python3 - "$1" "$2" << 'EOF'
import sys
s = float(sys.argv[1]); name = sys.argv[2]
V = [(x * s, y * s, z * s) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
F = [(0,1,3),(0,3,2),(4,6,7),(4,7,5),(0,4,5),(0,5,1),(2,3,7),(2,7,6),(0,2,6),(0,6,4),(1,5,7),(1,7,3)]
with open(name, "w") as f:
    f.write("solid cube\n")
    for t in F:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for i in t: f.write("   vertex %r %r %r\n" % V[i])
        f.write("  endloop\n endfacet\n")
    f.write("endsolid cube\n")
EOF
}
surface_tank() { printf 'tank: {shape: surface, file: %s}\nfill: {fraction: 0.5}\n%s\n' "$1" "$liquid" > "$2"; }
S=(--size 0.25 --modes 4 --quiet)
O=(--out "$work/out")

# ---- the rows of the issue's table ----
yaml "tank: {shape: sphere, radius: 1e308}\nfill: {fraction: 0.5}\n$liquid\n" r308.yaml
row 2 "radius: 1e308" -- modes r308.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1e154, length: 2e154}\nfill: {height: 1e154}\n$liquid\n" s154.yaml
row 2 "cylinder scaled by 1e154" -- modes s154.yaml "${O[@]}" --quiet
yaml "tank: {shape: cylinder, radius: 1e100, length: 2e100}\nfill: {height: 1e100}\n$liquid\n" s100.yaml
row 2 "cylinder scaled by 1e100" -- modes s100.yaml "${O[@]}" --quiet
stl_cube 1e38 cube38.stl; surface_tank cube38.stl cube38.yaml
row 2 "STL cube of side 1e38" -- modes cube38.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2, origin: [1e12, 0, 0]}\nfill: {height: 1}\n$liquid\n" o12.yaml
row 2 "origin at 1e12" -- modes o12.yaml "${S[@]}" "${O[@]}"
python3 - << 'EOF'
V = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
V[7] = (0.3, 0.4, -0.5)
F = [(0,1,3),(0,3,2),(4,6,7),(4,7,5),(0,4,5),(0,5,1),(2,3,7),(2,7,6),(0,2,6),(0,6,4),(1,5,7),(1,7,3)]
with open("selfx.off", "w") as f:
    f.write("OFF\n8 12 0\n" + "".join("%r %r %r\n" % v for v in V) + "".join("3 %d %d %d\n" % t for t in F))
W = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
W += [(x + 3, y, z) for x, y, z in W]
G = F + [(a + 8, b + 8, c + 8) for a, b, c in F]
with open("two.off", "w") as f:
    f.write("OFF\n16 24 0\n" + "".join("%r %r %r\n" % v for v in W) + "".join("3 %d %d %d\n" % t for t in G))
EOF
surface_tank selfx.off selfx.yaml
row 2 "self-intersecting surface" -- modes selfx.yaml "${S[@]}" "${O[@]}"
surface_tank two.off two.yaml
row 2 "two disjoint closed bodies" -- modes two.yaml "${S[@]}" "${O[@]}"
row 2 "tank file /dev/zero" -- modes /dev/zero "${S[@]}" "${O[@]}"
row 2 "tank file /dev/urandom" -- modes /dev/urandom "${S[@]}" "${O[@]}"
surface_tank /dev/zero devzero.yaml
row 2 "tank.file: /dev/zero" -- modes devzero.yaml "${S[@]}" "${O[@]}"
base "mesh: {size: 1e-6}" tiny.yaml
row 2 "mesh.size: 1e-6" -- modes tiny.yaml --quiet "${O[@]}"
base "analysis: {modes: 1000000000}" manymodes.yaml
row 2 "analysis.modes: 1000000000" -- modes manymodes.yaml --size 0.25 --quiet "${O[@]}"
base "analysis: {modes: 900}" modes900.yaml
row 2 "analysis.modes: 900 (> this mesh's limit)" -- modes modes900.yaml --size 0.5 --quiet "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: -1}\n$liquid\n" below.yaml
row 2 "fill.height: -1 (below the bottom)" -- modes below.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 0.1}\n$liquid\n" thin.yaml
row 2 "fill.height 0.1 with --size 0.25" -- modes thin.yaml "${S[@]}" "${O[@]}"
row 2 "fill fraction 1e-12" -- modes thin.yaml "${S[@]}" --fill-fraction 1e-12 "${O[@]}"
row 2 "liquid depth 1e-3 of the tank" -- modes thin.yaml "${S[@]}" --fill-height 0.002 "${O[@]}"
row 0 "fill fraction 0.999, upright cylinder (mesh)" -- mesh thin.yaml "${S[@]}" --fill-fraction 0.999 "${O[@]}"
row 0 "fill fraction 0.999, upright cylinder (modes)" -- modes thin.yaml "${S[@]}" --fill-fraction 0.999 "${O[@]}"
row 0 "fill fraction 0.9999, upright cylinder (modes)" -- modes thin.yaml "${S[@]}" --fill-fraction 0.9999 "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.999}\n$liquid\nanalysis: {method: 3d}\n" sph999.yaml
row 0 "fill fraction 0.999, sphere (3d modes)" -- modes sph999.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2, axis: [1, 0, 0]}\nfill: {fraction: 0.99999}\n$liquid\n" tanker.yaml
row 2 "horizontal cylinder 99.999 % full, --size 0.5 (free surface 0.07 m wide)" -- modes tanker.yaml --size 0.5 --modes 4 --quiet "${O[@]}"
yaml "tank: {shape: box, size: [2, 0.05, 1]}\nfill: {height: 0.5}\n$liquid\n" slot.yaml
row 2 "slot-like box 0.05 m wide, --size 0.25" -- modes slot.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1e5, length: 1e5}\nfill: {height: 5e4}\n$liquid\n" r1e5.yaml
row 2 "largest radius 1e5 with the smallest size 1e-4" -- modes r1e5.yaml --size 1e-4 --modes 4 --quiet "${O[@]}"
row 2 "largest radius 1e5, automatic size, accuracy 1e-8" -- modes r1e5.yaml --accuracy 1e-8 --quiet "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 1}\nliquid: {density: 1e300}\n" d300.yaml
row 2 "density: 1e300" -- analyze d300.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 1}\nliquid: {density: 1e-200}\n" d200.yaml
row 2 "density: 1e-200" -- analyze d200.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 1}\n$liquid\n" full.yaml
row 0 "fraction: 1, analyze (schema checked below)" -- analyze full.yaml --size 0.4 --quiet --out "$work/full"
python3 -m jsonschema -i "$work/full/results.json" "$here/schemas/results.schema.json" > schema.log 2>&1 &&
  echo "|  | fraction 1 results.json against schemas/results.schema.json | valid | valid |  |  |  |" ||
  { echo "|  | fraction 1 results.json against the schema | valid | FAIL |  |  | $(head -c 100 schema.log) |"; failures=$((failures + 1)); }
python3 -c "print('tank: [' + ', '.join(['1.5'] * 10000000) + ']')" > big.yaml
row 2 "50 MB YAML (10^7 numbers)" -- modes big.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n$liquid\nbody: {mass: 10, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\nsimulation: {time_step: 1e-9, end_time: 1e9}\n" steps.yaml
row 2 "simulate time_step 1e-9, end_time 1e9" -- simulate steps.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n$liquid\nbody: {mass: 10, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\nsimulation: {time_step: 10, end_time: 1}\n" dt.yaml
row 2 "simulate time_step 10, end_time 1" -- simulate dt.yaml "${S[@]}" "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n$liquid\n" sphere.yaml
mkdir -p linked && echo precious > victim && for f in mesh.vtu results.json .mesh.vtu.tmp1 .sloshfem-manifest; do ln -s "$work/victim" "linked/$f"; done
row 0 "symlinks planted at the output names" -- mesh sphere.yaml --size 0.4 --quiet --out "$work/linked"
[ "$(cat victim)" = precious ] && echo "|  | the planted links' target after the run | unchanged | unchanged |  |  |  |" ||
  { echo "|  | the planted links' target | unchanged | OVERWRITTEN |  |  |  |"; failures=$((failures + 1)); }
"$bin" modes sphere.yaml --size 0.4 --modes 3 --quiet --out "$work/older" > /dev/null 2>&1
cp "$work/older/results.json" older.json
row 2 "failed run into a directory with an older results.json" -- mesh sphere.yaml --fill-height 5 --quiet --out "$work/older"
cmp -s older.json "$work/older/results.json" && echo "|  | the older results.json after the failed run | kept intact | kept intact |  |  |  |" ||
  { echo "|  | the older results.json | kept intact | CHANGED |  |  |  |"; failures=$((failures + 1)); }
row 0 "mesh of tank X into the modes output of tank Y" -- mesh thin.yaml --size 0.4 --fill-height 0.8 --quiet --out "$work/older"
echo "|  | files in that directory afterwards | mesh.vtu results.json | $(ls "$work/older" | tr '\n' ' ')|  |  |  |"
touch afile
row 2 "--out /proc/x" -- mesh sphere.yaml --quiet --out /proc/x
row 2 "--out an existing file" -- mesh sphere.yaml --quiet --out "$work/afile"
row 2 '--out ""' -- mesh sphere.yaml --quiet --out ""
yaml 'tank: {shape: "cyl\\e]0;X\\a\\e[2J", radius: 1, length: 1}\nfill: {height: 1}\n'"$liquid"'\n' escape.yaml
row 2 'shape: "cyl\e]0;X\a\e[2J" (control characters)' -- mesh escape.yaml --quiet "${O[@]}"
row 2 "sweep --fill 0.5:1.5:0.5 (default --by fraction)" -- sweep sphere.yaml --fill 0.5:1.5:0.5 --size 0.4 --quiet "${O[@]}"
row 2 "--size 0x10" -- mesh sphere.yaml --size 0x10 --quiet "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1e-300, length: 1e-300}\nfill: {fraction: 0.5}\n$liquid\n" r300.yaml
row 2 "R = 1e-300" -- mesh r300.yaml --quiet "${O[@]}"

# ---- further YAML inputs ----
: > empty.yaml;                      row 2 "empty tank file" -- mesh empty.yaml --quiet "${O[@]}"
yaml "# only a comment\n" comment.yaml; row 2 "only a comment" -- mesh comment.yaml --quiet "${O[@]}"
yaml "a: 1\n---\nb: 2\n" twodocs.yaml; row 2 "two YAML documents" -- mesh twodocs.yaml --quiet "${O[@]}"
python3 -c "print('tank: ' + '[' * 100000 + ']' * 100000)" > deep.yaml
row 2 "100000 nested flow lists" -- mesh deep.yaml --quiet "${O[@]}"
python3 -c "
lines = ['a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]']
lines += ['a%d: &a%d [*a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d]' % ((i, i) + (i - 1,) * 10) for i in range(1, 10)]
print('\n'.join(lines))" > laughs.yaml
row 2 "billion laughs (aliases)" -- mesh laughs.yaml --quiet "${O[@]}"
head -c 4000 /dev/urandom > random.yaml; row 2 "4 kB of random bytes" -- mesh random.yaml --quiet "${O[@]}"
printf '\xff\xfet\x00a\x00n\x00k\x00' > utf16.yaml; row 2 "UTF-16 text" -- mesh utf16.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: \"1\"}\nfill: {fraction: 0.5}\n$liquid\n" quoted.yaml
row 2 'radius: "1" (a string)' -- mesh quoted.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: .nan}\nfill: {fraction: 0.5}\n$liquid\n" nan.yaml; row 2 "radius: .nan" -- mesh nan.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: -.inf}\nfill: {fraction: 0.5}\n$liquid\n" inf.yaml; row 2 "radius: -.inf" -- mesh inf.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: 1e-5}\nfill: {fraction: 0.5}\n$liquid\n" r5.yaml; row 2 "radius: 1e-5 (below 1e-4 m)" -- mesh r5.yaml --quiet "${O[@]}"
yaml "tank: {shape: box, size: [1, 1]}\nfill: {fraction: 0.5}\n$liquid\n" box2.yaml; row 2 "box size with 2 items" -- mesh box2.yaml --quiet "${O[@]}"
yaml "tank: {shape: box, size: [1, 1, 0]}\nfill: {fraction: 0.5}\n$liquid\n" box0.yaml; row 2 "box size with a 0" -- mesh box0.yaml --quiet "${O[@]}"
yaml "tank: {shape: cylinder, radius: 1, length: 1, axis: [0, 0, 0]}\nfill: {fraction: 0.5}\n$liquid\n" axis0.yaml; row 2 "axis [0, 0, 0]" -- mesh axis0.yaml --quiet "${O[@]}"
base "gravity: [0, 0, 0]" g0.yaml; row 2 "gravity [0, 0, 0]" -- mesh g0.yaml --quiet "${O[@]}"
base "gravity: [0, 0, -1e5]" g5.yaml; row 2 "gravity [0, 0, -1e5]" -- mesh g5.yaml --quiet "${O[@]}"
base "gravity: [0, 0, -1e-300]" g300.yaml; row 2 "gravity [0, 0, -1e-300]" -- mesh g300.yaml --quiet "${O[@]}"
base "body: {mass: 1, cg: [0, 0, 0], inertia: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}" spd.yaml; row 2 "inertia not positive definite" -- analyze spd.yaml --quiet "${O[@]}"
base "body: {mass: -1, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}" mneg.yaml; row 2 "body.mass -1" -- analyze mneg.yaml --quiet "${O[@]}"
base "analysis: {modes: 0}" m0.yaml; row 2 "analysis.modes 0" -- mesh m0.yaml --quiet "${O[@]}"
base "analysis: {modes: 1.5}" m15.yaml; row 2 "analysis.modes 1.5" -- mesh m15.yaml --quiet "${O[@]}"
base "analysis: {modes: 0x10}" mhex.yaml; row 2 "analysis.modes 0x10" -- mesh mhex.yaml --quiet "${O[@]}"
base "mesh: {order: 5}" o5.yaml; row 2 "mesh.order 5" -- mesh o5.yaml --quiet "${O[@]}"
base "mesh: {curved: maybe}" cm.yaml; row 2 "mesh.curved: maybe" -- mesh cm.yaml --quiet "${O[@]}"
base "mesh: {size: 0.1, surface_size: 0.2}" ss.yaml; row 2 "surface_size > size" -- mesh ss.yaml --quiet "${O[@]}"
base "mesh: {size: 50}" big_h.yaml; row 2 "mesh.size 50 (larger than the tank)" -- mesh big_h.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: 1, radius: 2}\nfill: {fraction: 0.5}\n$liquid\n" dup.yaml; row 2 "duplicate key" -- mesh dup.yaml --quiet "${O[@]}"
base "colour: red" unknown.yaml; row 2 "unknown top-level key" -- mesh unknown.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5, height: 1}\n$liquid\n" both.yaml; row 2 "fill height and fraction" -- mesh both.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {fraction: 1.5}\n$liquid\n" f15.yaml; row 2 "fill.fraction 1.5" -- mesh f15.yaml --quiet "${O[@]}"
yaml "tank: {shape: sphere, radius: 1}\nfill: {height: 2.5}\n$liquid\n" above.yaml; row 2 "fill.height above the top" -- mesh above.yaml --quiet "${O[@]}"
base "excitation: {type: shake, point: [0, 0, 0]}" ex.yaml; row 2 "excitation type unknown" -- simulate ex.yaml --quiet "${O[@]}"
base "excitation: {type: table, point: [0, 0, 0], file: /dev/zero}" exz.yaml; row 2 "excitation table /dev/zero" -- simulate exz.yaml --quiet "${O[@]}"
base "excitation: {type: step, point: [0, 0, 0], amplitude: [1e20, 0, 0]}" exa.yaml; row 2 "excitation amplitude 1e20 N" -- simulate exa.yaml --quiet "${O[@]}"
base "simulation: {time_step: 0.01, end_time: 1, output_every: 0}" oe.yaml; row 2 "output_every 0" -- simulate oe.yaml --quiet "${O[@]}"
base "simulation: {time_step: 1e-6, end_time: 5}" rows.yaml; row 2 "5e6 steps kept (output rows)" -- simulate rows.yaml --quiet "${O[@]}"
yaml "tank: {shape: capsule, radius: 1, length: 1, domes: {top: {ellipsoidal: 1e9}}}\nfill: {fraction: 0.5}\n$liquid\n" dome.yaml; row 2 "dome ratio 1e9" -- mesh dome.yaml --quiet "${O[@]}"

# ---- further surface files ----
: > empty.stl; surface_tank empty.stl s1.yaml; row 2 "empty STL" -- mesh s1.yaml --quiet "${O[@]}"
head -c 83 /dev/urandom > short.stl; surface_tank short.stl s2.yaml; row 2 "83 random bytes as STL" -- mesh s2.yaml --quiet "${O[@]}"
python3 -c "import sys; sys.stdout.buffer.write(b' ' * 80 + b'\xff\xff\xff\xff' + b'\0' * 100)" > count.stl
surface_tank count.stl s3.yaml; row 2 "binary STL announcing 2^32-1 triangles" -- mesh s3.yaml --quiet "${O[@]}"
stl_cube 1 nan.stl; sed -i '3s/.*/   vertex nan 0 0/' nan.stl; surface_tank nan.stl s4.yaml; row 2 "ASCII STL with a nan vertex" -- mesh s4.yaml --quiet "${O[@]}"
printf 'solid x\n garbage\n' > garbage.stl; surface_tank garbage.stl s5.yaml; row 2 "ASCII STL with garbage" -- mesh s5.yaml --quiet "${O[@]}"
stl_cube 1e-300 tinycube.stl; surface_tank tinycube.stl s6.yaml; row 2 "STL cube of side 1e-300" -- mesh s6.yaml --quiet "${O[@]}"
stl_cube 1 open.stl; head -n -8 open.stl > open2.stl; echo "endsolid cube" >> open2.stl; surface_tank open2.stl s7.yaml
row 2 "open STL (one facet removed)" -- mesh s7.yaml --quiet "${O[@]}"
stl_cube 1 inv.stl; sed -i 's/vertex/VERTEX/' inv.stl; awk '/VERTEX/ {v[++k] = $0; if (k == 3) {print v[1]; print v[3]; print v[2]; k = 0}; next} {print}' inv.stl | sed 's/VERTEX/vertex/' > inverted.stl
surface_tank inverted.stl s8.yaml; row 2 "inverted STL cube" -- mesh s8.yaml --quiet "${O[@]}"
printf 'OFF\n1099511627776 1 0\n0 0 0\n' > huge.off; surface_tank huge.off s9.yaml; row 2 "OFF announcing 2^40 vertices" -- mesh s9.yaml --quiet "${O[@]}"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 -3\n3 0 3 2\n3 1 2 3\n' > negidx.off; surface_tank negidx.off s10.yaml
row 2 "OFF with a negative index" -- mesh s10.yaml --quiet "${O[@]}"
printf 'OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n' > quad.off; surface_tank quad.off s11.yaml; row 2 "OFF with a quad" -- mesh s11.yaml --quiet "${O[@]}"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 nan\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > nan.off; surface_tank nan.off s12.yaml
row 2 "OFF with a nan coordinate" -- mesh s12.yaml --quiet "${O[@]}"
mkdir -p adir.stl; surface_tank adir.stl s13.yaml; row 2 "surface file is a directory" -- mesh s13.yaml --quiet "${O[@]}"
surface_tank missing.stl s14.yaml; row 2 "surface file missing" -- mesh s14.yaml --quiet "${O[@]}"
mkfifo fifo.stl; surface_tank fifo.stl s15.yaml; row 2 "surface file is a FIFO" -- mesh s15.yaml --quiet "${O[@]}"
ln -s /dev/zero zero.stl; surface_tank zero.stl s16.yaml; row 2 "surface file a symlink to /dev/zero" -- mesh s16.yaml --quiet "${O[@]}"
truncate -s 100M sparse.stl; surface_tank sparse.stl s17.yaml; row 2 "100 MB sparse STL (over 64 MiB)" -- mesh s17.yaml --quiet "${O[@]}"
python3 -c "print('OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3'); print('1\n' * 20000000)" > trail.off
surface_tank trail.off s18.yaml; row 2 "OFF with 40 MB of trailing lines" -- mesh s18.yaml --quiet "${O[@]}"
obj_tank() { printf '%b' "$1" > "$2"; surface_tank "$2" "$3"; }
obj_tank 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 9\n' badidx.obj o1.yaml
row 2 "OBJ face index past the vertices" -- mesh o1.yaml --quiet "${O[@]}"
obj_tank 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 inf\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' inf.obj o2.yaml
row 2 "OBJ with an inf coordinate" -- mesh o2.yaml --quiet "${O[@]}"
obj_tank 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' open.obj o3.yaml; row 2 "OBJ single triangle (open)" -- mesh o3.yaml --quiet "${O[@]}"
obj_tank 'v 0 0 0\nv 1e6 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' far.obj o4.yaml
row 2 "OBJ vertex at 1e6 (beyond 1e5 m)" -- mesh o4.yaml --quiet "${O[@]}"
obj_tank 'v 0 0 0\nv 1 0 0\nf 1 2 0\n' zeroidx.obj o5.yaml; row 2 "OBJ face index 0" -- mesh o5.yaml --quiet "${O[@]}"
obj_tank 'v 0 0\n' short.obj o6.yaml; row 2 "OBJ vertex with two coordinates" -- mesh o6.yaml --quiet "${O[@]}"
obj_tank 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 7\n3 1 2 3\n' badidx.ply p1.yaml
row 2 "PLY face index past the vertices" -- mesh p1.yaml --quiet "${O[@]}"
obj_tank 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' count.ply p2.yaml
row 2 "binary PLY announcing 4e9 vertices" -- mesh p2.yaml --quiet "${O[@]}"
obj_tank 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n' header.ply p3.yaml; row 2 "PLY without y, z properties" -- mesh p3.yaml --quiet "${O[@]}"
obj_tank 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n' truncated.ply p4.yaml
row 2 "truncated ASCII PLY" -- mesh p4.yaml --quiet "${O[@]}"
obj_tank 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 nan\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' nan.ply p5.yaml
row 2 "PLY with a nan coordinate" -- mesh p5.yaml --quiet "${O[@]}"
stl_cube 1e5 cube5.stl; python3 -c "
import sys; t = open('cube5.stl').read().replace('100000.0', '1e154'); open('cube154.stl', 'w').write(t)"
surface_tank cube154.stl s19.yaml; row 2 "STL cube with vertices at 1e154" -- mesh s19.yaml --quiet "${O[@]}"

# ---- further command lines ----
row 2 "no arguments" --
row 2 "unknown command" -- frobnicate sphere.yaml
row 2 "unknown option" -- mesh sphere.yaml --frob
row 2 "--size without a value" -- mesh sphere.yaml --size
row 2 "--size -1" -- mesh sphere.yaml --size -1 --quiet "${O[@]}"
row 2 "--size 1e6" -- mesh sphere.yaml --size 1e6 --quiet "${O[@]}"
row 2 "--size inf" -- mesh sphere.yaml --size inf --quiet "${O[@]}"
row 2 "--order 3" -- mesh sphere.yaml --order 3 --quiet "${O[@]}"
row 2 "--modes 0" -- mesh sphere.yaml --modes 0 --quiet "${O[@]}"
row 2 "--modes 1e300" -- mesh sphere.yaml --modes 1e300 --quiet "${O[@]}"
row 2 "--fill-height and --fill-fraction" -- mesh sphere.yaml --fill-height 1 --fill-fraction 0.5 --quiet "${O[@]}"
row 2 "--fill-fraction 2" -- mesh sphere.yaml --fill-fraction 2 --quiet "${O[@]}"
row 2 "--fill-height 1e-9" -- mesh sphere.yaml --fill-height 1e-9 --quiet "${O[@]}"
row 2 "--gravity-levels 0" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --gravity-levels 0 --quiet "${O[@]}"
row 2 "--gravity-levels abc" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --gravity-levels abc --quiet "${O[@]}"
row 2 "--by volume" -- sweep sphere.yaml --fill 0.2:0.4:0.1 --by volume --quiet "${O[@]}"
row 2 "sweep without --fill" -- sweep sphere.yaml --quiet "${O[@]}"
row 2 "--fill 1:0:0.1" -- sweep sphere.yaml --fill 1:0:0.1 --quiet "${O[@]}"
row 2 "--fill 0.1:0.9:1e-9 (too many levels)" -- sweep sphere.yaml --fill 0.1:0.9:1e-9 --quiet "${O[@]}"
row 2 "sweep --by height --fill 0.5:5:0.5 (above the top)" -- sweep sphere.yaml --by height --fill 0.5:5:0.5 --quiet "${O[@]}"
row 2 "validate with a file argument" -- validate sphere.yaml
row 2 "mesh with two tank files" -- mesh sphere.yaml sphere.yaml
row 2 "--out /dev/null" -- mesh sphere.yaml --quiet --out /dev/null
mkdir -p lockdir; exec 9> lockdir/.sloshfem.lock; flock -n 9
row 2 "--out locked by another run" -- mesh sphere.yaml --size 0.4 --quiet --out "$work/lockdir"
exec 9>&-

echo
echo "$n inputs, $failures failing"
[ "$failures" -eq 0 ]
