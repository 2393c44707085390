# SPDX-License-Identifier: MIT
# Pouring 2,000 soil spheres (radius 1.5 mm) into a 65Mn steel cup, then letting them settle.
# Materials: the seed paper's Table 3; soil-steel and soil-soil Hertz-Mindlin with the
# paper's mid-range parameters. Run:  tilth run examples/scenes/pour.yaml --out pour-out
seed: 1
simulation:
  gravity: [0, 0, -9.81]
  rayleigh_fraction: 0.19      # of the smallest particle's Rayleigh time, as in the paper
  skin: 3.0e-4                 # m
  domain: {min: [-0.1, -0.1, -0.01], max: [0.1, 0.1, 0.3]}
stop:
  end_time: 2.0                # s, an upper bound
  max_speed: 0.01              # m/s: at rest when the fastest sphere is slower than this
  settle_after: 0.3            # s, and only once every sphere has been poured
materials:
  soil: {density: 2610, shear_modulus: 1.15e7, poisson_ratio: 0.41}
  steel_65mn: {density: 7865, shear_modulus: 7.9e10, poisson_ratio: 0.3}
interactions:
  - materials: [soil, soil]
    model: hertz_mindlin
    parameters: {restitution: 0.5, friction: 0.5, rolling_friction: 0.1}
  - materials: [soil, steel_65mn]
    model: hertz_mindlin
    parameters: {restitution: 0.5, friction: 0.4, rolling_friction: 0.1}
geometry:
  - name: cup
    kind: cylinder
    material: steel_65mn
    parameters: {radius: 0.03, height: 0.08, bottom: true}
particles:
  - material: soil
    count: 2000
    rate: 8000                 # particles/s
    radius: 1.5e-3
    velocity: [0, 0, -0.5]
    region: {cylinder: {centre: [0, 0, 0], radius: 0.027, z_min: 0.06, z_max: 0.10}}
output:
  frame_interval: 0.05         # s
  geometry_force_interval: 0.01
  progress: true
