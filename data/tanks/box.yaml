# Rectangular box 2 m x 1 m x 1 m with 0.5 m of water: the analytic benchmark of
# docs/validation.md (lambda = k tanh(k h), k = pi sqrt((i/a)^2 + (j/b)^2)).
# No mesh.size: the default mesh graded from the free surface for mesh.accuracy (1e-4 relative
# eigenvalue error on the first ten modes, tests/modal/test_box_modes.cpp); analysis.modes does not
# change it.
tank:
  shape: box
  size: [2.0, 1.0, 1.0]
fill:
  height: 0.5
liquid: {density: 1000.0}
gravity: [0, 0, -9.81]
mesh: {order: 2}
analysis: {modes: 6}
