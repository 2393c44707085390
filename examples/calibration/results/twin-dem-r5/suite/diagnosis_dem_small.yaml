# The embedded DEM diagnosis suite (tilth-calibrate diagnose / twin with --simulator dem and no
# --suite): every experiment of the paper at a small scale, with the condition series that
# tell effects apart (two pile sizes and outlet heights; two drop heights), 1.5 mm spheres.
# Measured (Release, one thread, paper optimum G 0.4, C 0.04, E 0.404, A 0.522; mean +- sd of
# seeds 1-3): one design point (all five runs) costs 22-26 s of one core (user time, mean 24 s:
# funnels 2.3 + 8.0 s, rod drops 5.2 + 5.4 s, slope 3.2 s), 33-37 s wall on a loaded machine.
#   funnel 500 spheres, outlet 30 mm:  repose_angle 27.6 +- 1.8 deg, pile_height 14.4 mm, toe radius 30 mm
#   funnel 1000 spheres, outlet 40 mm: repose_angle 35.9 +- 1.9 deg, pile_height 20.1 mm, toe radius 37 mm
#   rod drop 50 mm: insertion_depth 9.9 +- 1.8 mm;  150 mm: 17.7 +- 1.1 mm (paper, measured: 19.3 mm)
#   slope: sliding_angle 17.1 +- 2.8 deg (the lump creeps, partly rolling, before it slides)
# At these sizes the first spheres spread a pad about 30 mm in radius on the steel plate and the
# pile grows on it, so the angle rises with the pile size and with cohesion (not the paper's
# 24,000-sphere angle of 36.9 deg); keep the outlet above the pile (a pile that reaches it
# blocks the funnel, which then runs to max_time) and its diameter >= 22 mm (a cohesive stream
# arches in a 10-16 mm outlet at 2000 spheres/s). Keys:
#   name, description
#   settings: EXPERIMENT: {key: value, ...}     fixed parameters of every run of it
#   groups: - experiment: NAME                  one entry per experiment
#             conditions: [{key: value}, ...]   one run per condition and design point ({} = as set)
#             observables: [NAME, ...]          what the diagnosis compares
#   calibration: - {parameter: KEY, low: X, high: Y}   theta (default: the paper's G, C, E, A)
#   design: {runs_per_dimension: N, min_runs: N}        emulator design sizes
name: dem-small
description: repose funnel (500 and 1000 spheres), rod drop (two heights), slope friction; 1.5 mm spheres
settings:
  repose-funnel: {funnel_top_diameter: 0.05, funnel_outlet_diameter: 0.022, plate_size: 0.15, max_time: 3}
  rod-drop: {container_diameter: 0.035, bed_depth: 0.025}
  slope-friction: {scale: 0.5, tilt_rate: 10, initial_angle: 8}
groups:
  - experiment: repose-funnel
    conditions: [{particles: 500, outlet_height: 0.03}, {particles: 1000, outlet_height: 0.04}]
    observables: [repose_angle, pile_height, pile_toe_radius, bulk_density]
  - experiment: rod-drop
    conditions: [{drop_height: 0.05}, {drop_height: 0.15}]
    observables: [insertion_depth, peak_deceleration]
  - experiment: slope-friction
    conditions: [{}]
    observables: [sliding_angle]
calibration:
  - {parameter: surface_energy, low: 0.2, high: 0.8}
  - {parameter: soil_rolling_friction, low: 0.02, high: 0.08}
  - {parameter: steel_friction, low: 0.3, high: 0.9}
  - {parameter: soil_restitution, low: 0.2, high: 0.8}
design: {runs_per_dimension: 4, min_runs: 16}
