# Spherical tank half full of water (fill by volume fraction).
tank:
  shape: sphere
  radius: 1.0
fill:
  fraction: 0.5
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
mesh: {order: auto, curved: true}  # no size: graded for mesh.accuracy 1e-4 (docs/performance.md)
analysis: {modes: 10}
