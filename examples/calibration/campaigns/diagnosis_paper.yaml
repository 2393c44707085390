# The diagnosis of the seed paper's own measurements (paper_measurements.yaml: repose angle,
# rod insertion depth, sliding angle). The measured conditions are the paper's (24,000 spheres,
# 0.5 deg/s tilt); simulating them in a design of emulator runs is out of reach on a 2-core
# machine, so each experiment runs at a small stand-in size below (groups without conditions
# match any measured condition): the diagnosis then says what the three numbers can tell about
# a small-scale model of them. The funnel's and rod's other observables come from the same runs
# and are not measured: they are where the report looks for a measurement that would tell more.
# The slope starts at 6 deg: from 12 deg, 8 of 37 lumps (low rolling friction) had failed before
# the tilt began and reported the start angle; settled at 6 deg, the same lump fails at 11 deg.
name: paper-small
description: repose funnel 1,500 spheres, rod drop in a quarter-size bed, slope at 4 deg/s from 6 deg; G, C, E calibrated
settings:
  repose-funnel: {particles: 1500}
  rod-drop: {scale: 0.25, drop_height: 0.15}
  slope-friction: {tilt_rate: 4, initial_angle: 6}
groups:
  - experiment: repose-funnel
    observables: [repose_angle, flank_curvature, toe_runout, apex_rounding, bulk_density]
  - experiment: rod-drop
    observables: [insertion_depth, peak_deceleration, time_to_rest]
  - experiment: slope-friction
    observables: [sliding_angle]
calibration:
  - {parameter: surface_energy, low: 0.2, high: 0.8}
  - {parameter: soil_rolling_friction, low: 0.02, high: 0.08}
  - {parameter: steel_friction, low: 0.3, high: 0.9}
design: {runs_per_dimension: 2, min_runs: 6}
