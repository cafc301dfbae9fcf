# Upright circular cylinder with two anti-slosh ring baffles fixed to the wall (docs/geometry.md,
# "Internal hardware"): baffle heights are along the tank axis from the bottom, the inner radius
# is the opening, the width w = R - inner_radius. The upper baffle sits 0.45 R below the free
# surface, where it lowers the first frequency and damps it (Miles 1958, docs/damping.md).
# Coaxial rings keep the tank of revolution: `auto` runs it on the meridian path with the rings
# cut out of the section (docs/axisymmetric.md); `--method 3d` meshes it in 3-D, where thickness
# R/33 keeps the example quick (R/50 rings mesh as well: 82 000 tetrahedra against 49 000 at
# these settings; docs/geometry.md, "Meshing thin internals").
tank:
  shape: cylinder
  radius: 1.0
  length: 2.5
internals:
  - {type: ring_baffle, height: 0.5, inner_radius: 0.8, thickness: 0.03}
  - {type: ring_baffle, height: 1.05, inner_radius: 0.8, thickness: 0.03}
fill:
  height: 1.5
liquid: {density: 998.0, name: water}
gravity: [0, 0, -9.81]
mesh: {accuracy: 1e-3, order: auto, curved: true}
analysis: {modes: 6}
