source: physical
description: "twin case-001 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 32.75044814689675, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.017407795134407857, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.026208872470504626, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1325.5679575801726, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 41.52647968439217, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02441448593247292, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.032455800493742124, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1377.8851758754008, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.00671514819195776, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 204.82311713987272, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.010872066320965407, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 429.31763201106264, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 24.675349742282336, sd: 0.5606154146503649, n: 1, unit: deg}
