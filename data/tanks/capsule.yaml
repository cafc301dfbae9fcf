# Launcher-like liquid-oxygen tank: cylindrical barrel with 0.7 ellipsoidal domes at both ends,
# 60 % full, under 25 m/s^2 of apparent acceleration (gravity plus thrust), coupled to a
# 2000 kg rigid structure. The barrel runs from z = 0 to z = 4; the domes extend 1.05 m beyond.
tank:
  shape: capsule
  radius: 1.5
  length: 4.0
  domes: {bottom: {ellipsoidal: 0.7}, top: {ellipsoidal: 0.7}}
fill:
  fraction: 0.6
liquid: {density: 1141.0, name: lox}   # name: viscosity and surface tension from the table (docs/damping.md)
gravity: [0, 0, -25.0]
body:
  mass: 2000.0
  cg: [0, 0, 3.0]
  inertia: [[12000.0, 0, 0], [0, 12000.0, 0], [0, 0, 4500.0]]
mesh: {order: auto, curved: true}  # no size: graded for mesh.accuracy 1e-4 (docs/performance.md)
analysis: {modes: 10}
# `sloshfem simulate`: a lateral sine sweep through the first sloshing frequencies, applied at
# the structure's interface ring, integrated with the energy-conserving Newmark scheme.
excitation:
  type: sine_sweep
  point: [0, 0, 6.0]
  amplitude: [500.0, 0, 0]
  f0: 0.2
  f1: 2.0
  duration: 30.0
simulation: {time_step: 0.005, end_time: 40.0, output_every: 10, gravity_stiffness: true}
