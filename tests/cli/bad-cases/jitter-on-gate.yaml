# A jitter on a gate: a gate is a rigid lattice of wall particles.
name: base
dimension: 2
particle_spacing: 0.01
gravity: [0.0, -9.81]
domain:
  min: [-0.05, -0.05]
  max: [0.45, 0.40]
time:
  end: 1.0
  output_interval: 0.05
materials:
  - name: water
    kind: fluid
    density: 1000.0
    kinematic_viscosity: 1.0e-6
  - name: sand
    kind: solid
    density: 2650.0
    friction_coefficient: 0.4
  - name: tank
    kind: wall
  - name: gate
    kind: wall
geometry:
  tanks:
    - material: tank
      min: [0.0, 0.0]
      max: [0.4, 0.3]
      wall_layers: 1
      dummy_layers: 2
  blocks:
    - material: water
      min: [0.0, 0.0]
      max: [0.1, 0.2]
    - material: sand
      min: [0.2, 0.0]
      max: [0.3, 0.05]
    - material: gate
      min: [0.3, 0.0]
      max: [0.33, 0.1]
      jitter: 0.1
      motion:
        velocity: [0.0, 0.05]
        stop: 1.0
numerics:
  courant: 0.2
