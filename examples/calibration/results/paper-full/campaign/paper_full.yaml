# SPDX-License-Identifier: MIT
# The seed paper's calibration campaign at the paper's scale (24,000 spheres of 1.5 mm in the
# funnel, the full rod-drop bed): `tilth-calibrate run --full`. A funnel run takes about 35 min
# on one core of the 2-core build machine (17 min on two threads, `--threads 2`), and the
# campaign about 50 of them: about 14 h there; on a cluster, mpirun (examples/calibration/README.md).
name: paper-full
description: >-
  Seed paper campaign at paper scale (Plackett-Burman on A..G, steepest ascent, Box-Behnken,
  optimisation to the measured repose angle 36.03 deg, verification by repose angle and rod drop).
seed: 1
measurements: paper_measurements.yaml
target:
  experiment: repose-funnel
  observable: repose_angle
  sd: 1.0   # stated, not measured: the paper gives no sd for the repose angle
settings:
  repose-funnel: {scale: 1}
  rod-drop: {scale: 1}
factors:
  - {symbol: A, parameter: soil_restitution, low: 0.2, high: 0.8}
  - {symbol: B, parameter: soil_friction, low: 0.3, high: 0.9}
  - {symbol: C, parameter: soil_rolling_friction, low: 0.02, high: 0.08}
  - {symbol: D, parameter: steel_restitution, low: 0.2, high: 0.8}
  - {symbol: E, parameter: steel_friction, low: 0.3, high: 0.9}
  - {symbol: F, parameter: steel_rolling_friction, low: 0.1, high: 0.3}
  - {symbol: G, parameter: surface_energy, low: 0.2, high: 0.8}
screening: {runs: 12, centre_points: 3, alpha: 0.05, max_factors: 4}
steepest: {rule: sign, step: 0.5, runs: 5, start: corner}
box_behnken: {centre_points: 5, model: quadratic, reduce: true}
verification:
  - {experiment: repose-funnel, observable: repose_angle, replicates: 5, paper: 36.91}
  - {experiment: rod-drop, observable: insertion_depth, replicates: 8, paper: 0.01898}
paper_data: /work/main/examples/calibration/data/paper
