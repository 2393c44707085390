source: physical
description: "twin case-015 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 41.61002638841797, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.014455759928693778, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.028979416156215163, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1380.4860534955437, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 35.16648773241349, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.018907976008682784, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.0357496677414295, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1431.2642700789354, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.006358721007961179, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 146.9052598613764, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013515524175894349, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 286.2825225758207, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 28.067946475571617, sd: 0.5606154146503649, n: 1, unit: deg}
