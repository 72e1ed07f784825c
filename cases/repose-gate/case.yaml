# Quasi-static repose: the paper's soil column (0.15 m x 0.30 m, Kim, Yu & Ahn 2018) held by a
# frictionless gate that is lifted slowly (0.05 m/s), so the soil runs out beneath it and builds a
# heap at its angle of repose, which eq. 11 of the paper expects at tan(theta) = mu.
# Sweep the friction with --set materials.0.friction_coefficient=MU (scripts/repose_sweep.sh).
name: repose-gate
dimension: 2
particle_spacing: 0.005            # m (l0)
gravity: [0.0, -9.81]              # m/s^2
domain:                            # m
  min: [-0.05, -0.05]
  max: [1.05, 1.20]
time:
  end: 11.0                        # s: the gate clears the column by 6.7 s; a mu >= 0.6 column
                                   # fails only then, so the hold is measured over 9 -> 11 s
  output_interval: 0.25            # s
materials:
  - name: soil
    kind: solid
    density: 1000.0                # kg/m^3
    friction_coefficient: 0.4      # -
  - name: tank
    kind: wall                     # wall friction: the soil's (no coefficient given)
  - name: gate
    kind: wall
    friction_coefficient: 0.0      # - (a smooth gate: it must not drag the soil up)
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
    - material: gate               # three rows of wall particles against the column's right face
      min: [0.15, 0.0]
      max: [0.165, 0.32]
      motion:
        velocity: [0.0, 0.05]      # m/s, upwards
        start: 0.0                 # s
        stop: 7.0                  # s: 0.35 m of lift, clear of the 0.30 m column
numerics:
  # A particle thrown off the heap over the far wall must not end the run (as the paper
  # cases allow): at most 10 of the 1 800 may leave the domain.
  max_lost_particles: 10
  # Friction stage `projected`: friction after the pressure correction, then the pressure solved
  # again for the friction's velocity change. With the default `corrected` the friction alters
  # the divergence the pressure had made right, the pressure rings in an uneven packing and the
  # heap creeps down by an O(dt) error (tan(theta)/mu 0.54 at l0 = 5 mm, mu = 0.4, dt 1e-3 s;
  # 1.09 only at 1e-4 s, 0.52 at l0 = 2.5 mm). With `projected`, mu = 0.4: 0.76 / 0.78-0.83 at
  # dt 1e-3 / 2.5e-4 s at 5 mm, 0.66 / 0.76 at 2.5 mm, for twice the pressure iterations a step
  # (docs/solid-model.md, "Session 6").
  dt_max: 2.5e-4                   # s
  friction:
    stage: projected
