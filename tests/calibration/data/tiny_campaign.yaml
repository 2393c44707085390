# SPDX-License-Identifier: MIT
# A tiny campaign for the tests: 300 spheres of 3 mm per funnel run (about a second on one
# core), three factors, few runs; every stage runs, so the whole pipeline is exercised.
name: tiny
description: tiny test campaign
seed: 7
measurements: ../../../examples/calibration/campaigns/paper_measurements.yaml
target: {experiment: repose-funnel, observable: repose_angle, sd: 1.0}
settings:
  repose-funnel: {particles: 300, particle_radius: 0.003, funnel_outlet_diameter: 0.04, generation_rate: 30000, rest_speed: 0.05, max_time: 1.0, outlet_height: 0.06, toe_exclusion_height: 0.002}
  rod-drop: {scale: 0.1, particle_radius: 0.0025}
factors:
  - {symbol: C, parameter: soil_rolling_friction, low: 0.02, high: 0.3}
  - {symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}
  - {symbol: G, parameter: surface_energy, low: 0.2, high: 2.0}
screening: {runs: 12, centre_points: 2, max_factors: 3}
steepest: {runs: 3, step: 0.5}
box_behnken: {centre_points: 3}
verification:
  - {experiment: repose-funnel, observable: repose_angle}
  - {experiment: rod-drop, observable: insertion_depth}
