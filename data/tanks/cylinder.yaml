# Upright circular cylinder half full of water: the README default and the analytic benchmark
# of docs/validation.md (lambda_mn = (k/R) tanh(k h/R), k a zero of J_m').
tank:
  shape: cylinder
  radius: 1.0
  length: 2.0
fill:
  height: 1.0
liquid: {density: 1000.0, name: water}   # name: viscosity and surface tension from the table (docs/damping.md)
gravity: [0, 0, -9.81]
# No mesh.size: the default mesh graded from the free surface for mesh.accuracy (1e-4 relative
# eigenvalue error on the first ten modes, docs/performance.md).
mesh: {accuracy: 1e-4, order: auto, curved: true}
# analysis.method auto (the default) runs this tank on the meridian path, damping estimates
# included (docs/axisymmetric.md); the README's main job passes --method 3d for the 3-D engine.
analysis: {modes: 10}
