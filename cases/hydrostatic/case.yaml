# Water at rest in a tank: the pressure must be hydrostatic (rho g h) and the water must stay at
# rest. 0.2 m wide, water 0.2 m deep in a tank 0.3 m high.
name: hydrostatic
dimension: 2
particle_spacing: 0.005            # m
gravity: [0.0, -9.81]              # m/s^2
domain:
  min: [-0.05, -0.05]              # m
  max: [0.25, 0.40]                # m
time:
  end: 1.0                         # s
  output_interval: 0.05            # s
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
      min: [0.0, 0.0]
      max: [0.2, 0.3]
      wall_layers: 1
      dummy_layers: 2
  blocks:
    - material: water
      min: [0.0, 0.0]
      max: [0.2, 0.2]
numerics:
  stabilising_viscosity: 1.0e-3    # m^2/s, numerical damping of the core noise (method.md 10.1)
