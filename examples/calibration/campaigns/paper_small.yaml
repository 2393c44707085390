# SPDX-License-Identifier: MIT
# The seed paper's calibration campaign on its measurements, at a small scale that runs to the
# end in minutes on two cores (`tilth-calibrate run` with no campaign file runs this one).
#
# Sizing (measured on the 2-core build machine, one DEM thread per run): the paper's funnel
# (24,000 spheres of 1.5 mm) is hours per run; 2,400 spheres of 1.5 mm took 135 s; 480 spheres
# of 1.5 mm spread into a single layer (pile 6 mm high: no flank to fit). 800 spheres of
# 2.5 mm through a 35 mm outlet (14 diameters: no arching) take about 8 s: the radius sets
# both the count for a pile of measurable height and the time step (Rayleigh time ~ R), and
# the higher generation rate and rest speed cut the simulated time to under a second. The
# pile is then a different condition from the paper's (JKR cohesion relative to weight falls
# as 1/R^2), so the calibrated values are this scale's, not the paper's. The low-cohesion
# corners of the screening box make piles about 1 cm high: the toe exclusion is one radius
# (not the default two diameters, 1 cm) so the flank fit window is not empty.
name: paper-small
description: >-
  Seed paper campaign (Plackett-Burman on A..G, steepest ascent, Box-Behnken, optimisation
  to the measured repose angle 36.03 deg, verification by repose angle and rod drop) at small scale.
seed: 1
measurements: paper_measurements.yaml
target:
  experiment: repose-funnel
  observable: repose_angle
  # The paper gives the mean of 5 tests and no sd; 1 deg is stated here (the sd of the
  # paper's 15 sliding-angle tests is 1.0 deg), not measured.
  sd: 1.0
settings:
  repose-funnel: {particles: 800, particle_radius: 0.0025, funnel_outlet_diameter: 0.035, generation_rate: 8000,
                  rest_speed: 0.03, max_time: 3, toe_exclusion_height: 0.0025}
  # The rod is 3 mm across: with 5 mm grains it rests on one or two of them (0.5 mm
  # insertion), so the bed keeps the paper's 1.5 mm spheres, a fifth of its volume (~11 s).
  rod-drop: {scale: 0.2}
# Table 4's levels.
factors:
  - {symbol: A, parameter: soil_restitution, low: 0.2, high: 0.8}
  - {symbol: B, parameter: soil_friction, low: 0.3, high: 0.9}
  - {symbol: C, parameter: soil_rolling_friction, low: 0.02, high: 0.08}
  - {symbol: D, parameter: steel_restitution, low: 0.2, high: 0.8}
  - {symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}
  - {symbol: F, parameter: steel_rolling_friction, low: 0.1, high: 0.3}
  - {symbol: G, parameter: surface_energy, low: 0.2, high: 0.8}
screening:
  runs: 12            # Table 5
  centre_points: 3    # replicated with different seeds: pure error
  alpha: 0.05
  max_factors: 4      # the paper went on with G, C, E, A
  # factors: [G, C, E, A]   # uncomment to choose by hand (e.g. after --stop-after screening)
steepest: {rule: sign, step: 0.5, runs: 5, start: corner}   # Table 7
box_behnken: {centre_points: 5, model: quadratic, reduce: true}  # Table 8: 24 + 5 runs
verification:
  - {experiment: repose-funnel, observable: repose_angle, replicates: 2, paper: 36.91}
  - {experiment: rod-drop, observable: insertion_depth, replicates: 2, paper: 0.01898}
paper_data: ../data/paper
