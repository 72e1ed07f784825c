# Kim, Yu & Ahn (2018), table 1, case Solid1: a 2D column of solid (granular) particles with
# friction coefficient 0.2 collapses against the left wall of the same tank as the fluid cases.
# Column 0.15 m wide x 0.30 m high (30 x 60 particles), tank 1.0 m x 0.6 m.
name: solid1
dimension: 2
particle_spacing: 0.005            # m (l0)
gravity: [0.0, -9.81]              # m/s^2
domain:                            # m
  min: [-0.05, -0.05]
  max: [1.05, 1.20]
time:
  end: 4.0                         # s (the run stops earlier once settled)
  output_interval: 0.05            # s
materials:
  - name: soil
    kind: solid
    density: 1000.0                # kg/m^3 (paper)
    friction_coefficient: 0.2      # - (paper's Solid1)
  - name: tank
    kind: wall                     # wall friction: the soil's (no coefficient given)
geometry:
  tanks:
    - material: tank
      min: [0.0, 0.0]
      max: [1.0, 0.6]
      wall_layers: 1
      dummy_layers: 2
  blocks:
    - material: soil
      min: [0.0, 0.0]
      max: [0.15, 0.30]
settle:
  max_speed: 1.0e-3                # m/s
  hold: 0.5                        # s
numerics:
  # The collapse needs a finer step than the default Courant number (0.2) gives. Its deposit at
  # 4 s changes with C down to 0.05 and not below (solid1 3.4 / 5.2 / 6.7 / 6.7 degrees, solid2
  # 12.1 / 13.4 / 14.4 / 14.8 at C = 0.2 / 0.1 / 0.05 / 0.025), and with 0.2 the flowing mass
  # throws particles off the heap. Pairs that friction has held on top of each other are thrown
  # apart later, at rest; collision_separation moves them apart. Of 12 solid2 runs moved by a
  # round-off-sized jitter, with neither 3 lost a particle and a fourth threw one at 18 m/s; with
  # only one of the two (C = 0.1 or the separation) 4 and 2 still lost some (up to 6 and 5);
  # with both, none (docs/solid-model.md, session 25).
  courant: 0.05                    # - (default 0.2)
  collision_separation: 0.1        # - (default 0: off)
  # Should particles still be thrown out, up to 10 are removed and counted in run.json instead
  # of stopping the run; more stop it.
  max_lost_particles: 10
