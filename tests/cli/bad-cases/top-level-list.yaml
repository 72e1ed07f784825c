# Bad case: a list instead of a map of keys.
- dimension: 2
- particle_spacing: 0.01
