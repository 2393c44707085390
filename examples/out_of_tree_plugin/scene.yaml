# SPDX-License-Identifier: MIT
# A small cohesive heap on a plate, with the third-party model for soil-soil contacts.
seed: 7
simulation:
  rayleigh_fraction: 0.19
stop:
  end_time: 0.15
materials:
  soil: {density: 2610, shear_modulus: 1.15e7, poisson_ratio: 0.41}
  steel: {density: 7865, shear_modulus: 7.9e10, poisson_ratio: 0.3}
interactions:
  - materials: [soil, soil]
    model: linear_cohesion
    parameters: {normal_stiffness: 2000, restitution: 0.4, friction: 0.5, cohesion_force: 1.0e-4}
  - materials: [soil, steel]
    model: hertz_mindlin
    parameters: {restitution: 0.5, friction: 0.4}
geometry:
  - {name: plate, kind: plane, material: steel}
particles:
  - material: soil
    count: 300
    radius: 1.5e-3
    region: {box: {min: [-0.015, -0.015, 0.001], max: [0.015, 0.015, 0.03]}}
output:
  frame_interval: 0.05
  progress: false
