body: {mass: 100.0, cg: [0, 0, 0], inertia: [[10, 0, 0], [0, 10, 0], [0, 0, 10]]}
acceleration: [0, 0, -9.81]
tanks:
  - name: a
    tank:
      tank: {shape: sphere, radius: 0.5}
      liquid: {density: 1000.0}
    position: [1, 0, 0]
    fill: {fraction: 0.5}
schedule:
  - {time: 0.0, acceleration: [0, 0, -9.81], fill: {a: {fraction: 0.5}}}
  - {time: 1.0, acceleration: [0, 0, -9.81], fill: {a: {fraction: 0.4}}}
