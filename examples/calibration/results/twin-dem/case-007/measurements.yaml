source: physical
description: "twin case-007 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 81.0577810103167, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.031641297271967225, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.018526401381983578, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1230.8685251750157, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 70.22491777498941, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.04149681100045888, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.021481590685885413, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1317.249352032797, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.008695051664880571, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 136.916254612649, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.017369715353372617, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 220.2469880276128, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.856155444063594, sd: 0.5606154146503649, n: 1, unit: deg}
