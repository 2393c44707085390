# SPDX-License-Identifier: MIT
# The paper's repose angle and rod depth, the depth in millimetres: a campaign must refuse it
# (the rod drop reports insertion_depth in m), not compare 19.31 mm with metres.
source: physical
description: the seed paper's measurements, the rod depth in mm
records:
  - experiment: repose-funnel
    conditions: {particles: 24000, outlet_height: 0.10}
    observables:
      repose_angle: {value: 36.03, sd: null, n: 5, unit: deg}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 19.31, sd: null, n: 8, unit: mm}
