# A small 3D dam break: a water column 0.1 x 0.1 x 0.2 m against the left wall of a box
# 0.4 m long, 0.1 m wide and 0.3 m high, l0 = 10 mm. Shows that the 3D code path runs.
name: dam-break-3d
dimension: 3
particle_spacing: 0.01             # m
gravity: [0.0, 0.0, -9.81]         # m/s^2
domain:
  min: [-0.05, -0.05, -0.05]       # m
  max: [0.45, 0.15, 0.60]          # m
time:
  end: 0.3                         # s
  output_interval: 0.02            # s
materials:
  - name: water
    kind: fluid
    density: 1000.0                # kg/m^3
    kinematic_viscosity: 1.0e-6    # m^2/s
  - name: tank
    kind: wall
geometry:
  tanks:
    - material: tank
      min: [0.0, 0.0, 0.0]
      max: [0.4, 0.1, 0.3]
      wall_layers: 1
      dummy_layers: 2
  blocks:
    - material: water
      min: [0.0, 0.0, 0.0]
      max: [0.1, 0.1, 0.2]
numerics:
  stabilising_viscosity: 1.0e-3    # m^2/s, numerical damping of the core noise (method.md 10.1)
